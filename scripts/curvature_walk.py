"""Where the negative curvature of the walk's Lagrangian comes from.

Usage::

    OMP_NUM_THREADS=1 python scripts/curvature_walk.py [--config configs/walk.yaml]
        [--at library,cold5,held31] [--top 8] [--json out.json] [--probe NAME]

At an iterate (x, λ, z) of the walk's NLP (``library``: the shipped library gait with its
multipliers, in the NLP they belong to; ``coldK``: IPOPT stopped after K iterations
(``max_iter``) from the sagittal-stage start, its x and multipliers; ``heldK``: the same for
the cold walk's first 55-DOF solve, the arms held), the Hessian of the
Lagrangian W = ∇²(f + λᵀg) (scaled NLP, as IPOPT sees it) is split by term:

* ``objective``: ∇²f (effort, force regularization, midpoint smoothing: all convex);
* ``rnea``: the equation-of-motion rows' inverse dynamics, Σ_j ∇²(μ_jᵀ ID(q_j, v_j, a_j));
* ``contact_force``: their contact generalized force, −Σ_j ∇²(μ_jᵀ J(q_j)ᵀ f_j);
* ``passive``: their passive moments, −Σ_j ∇²(μ_jᵀ τ_pass(q_j, v_j));
* ``contact_kinematics``: the stance, no-penetration, clearance and foot-distance rows;
* ``others``: every other row (linear ones give 0);
* ``barrier``: IPOPT's primal-dual barrier terms, Σ_x = z_L/(x − x_L) + z_U/(x_U − x) and
  A_Iᵀ Σ_s A_I for the inequality rows (slacks s = g(x)),

with μ_j = λ_j / s the multipliers of point j's EOM rows in N m (s: the rows' scales).
IPOPT's inertia test passes without a perturbation δ_w exactly when the reduced matrix
Zᵀ(W + Σ)Z is positive definite, Z an orthonormal basis of the null space of the equality
rows' Jacobian (fixed unknowns removed, as IPOPT removes them); δ_w must exceed minus its
most negative eigenvalue. The script computes that matrix densely, its most negative
eigenvalues, and for each eigenvector u the contribution uᵀZᵀH_tZu of every term t (they
add up to the eigenvalue), where the direction Zu lives (q, v, a, τ, f; which DOF; which
point), and each term's own projected spectrum. It also lists the constraint groups by their
largest multiplier, and the stance rows so (labelled by point, contact point and axis) with
each loaded set's least singular value where it is first loaded, at the guess and at the
iterate: multipliers that grow without bound mark rows that are nearly dependent
(``--at held31 --probe in-order-rows``, the previous version's stance rows: 3.1e8 on the
heel's and the first metatarsal's fore-aft rows in foot flat; docs/walking.md, Speed).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
import scipy.sparse as sp  # noqa: E402

from predyn.config import load_config  # noqa: E402
from predyn.tasks.walk import library as gait_library  # noqa: E402
from predyn.tasks.walk import run as walk  # noqa: E402

KINEMATIC_GROUPS = ("contact_stance", "contact_no_penetration", "swing_clearance",
                    "foot_distance")
TERMS = ("objective", "rnea", "contact_force", "passive", "contact_kinematics", "others",
         "barrier")


# -- iterates ------------------------------------------------------------------------------
def library_iterate(pred):  # noqa: ANN001, ANN201
    gait = gait_library.nearest(pred)
    if gait is None:
        raise SystemExit("no library entry matches the config")
    scales = gait_library.library_scale_guess(pred, gait)
    if scales is not None:
        pred.study.transcription.scale_guess = scales
    nlp = pred.study.transcription.transcribe(pred.problem,
                                              gait_library.library_guess(pred, gait))
    lam = gait_library.library_multipliers(gait)
    return nlp, np.asarray(nlp.x0, float), lam["lam_x"], lam["lam_g"], {"entry":
                                                                        gait.folder.name}


def _sagittal_start(pred, cfg):  # noqa: ANN001, ANN202
    # (the stage's generated sagittal model is written into a scratch folder)
    stage = walk.build(walk.sagittal_stage_config(cfg, pred), Path(tempfile.mkdtemp()),
                       log=None)
    first = stage.study.solve(walk.kinematic_guess(stage))
    first.summary["contact_frames"] = [p.frame for p in stage.contact.points]
    return walk.guess_from(pred, first)


def _stopped(pred, nlp, iterations: int):  # noqa: ANN001, ANN202
    solver = dataclasses.replace(pred.study.solver, max_iterations=iterations, stream=None,
                                 progress_every=0)
    res = solver.solve(nlp)
    reg = res.stats.get("iterations", {}).get("regularization_size", [])
    return nlp, res.x, res.lam_x, res.lam_g, {
        "status": res.status, "iterations": res.iterations,
        "constraint_violation": res.constraint_violation,
        "regularization_size": [float(r) for r in reg]}


def cold_iterate(pred, cfg, iterations: int):  # noqa: ANN001, ANN201
    nlp = pred.study.transcription.transcribe(pred.problem, _sagittal_start(pred, cfg))
    return _stopped(pred, nlp, iterations)


def held_iterate(pred, cfg, iterations: int):  # noqa: ANN001, ANN201
    """The cold walk's first 55-DOF solve (the arms held, ``walk.solve_arms_held_first``)
    stopped after ``iterations``; returns its prediction too (its problem is not ``pred``'s)."""
    held = walk.arms_held_prediction(pred, None, log=None)
    guess = walk.ground_start(held, _sagittal_start(pred, cfg))
    return (held, *_stopped(held, held.study.transcription.transcribe(held.problem, guess),
                            iterations))


def multiplier_report(nlp, lam_g: np.ndarray, top: int) -> str:  # noqa: ANN001
    """The constraint groups by their largest |multiplier| (scaled NLP, as IPOPT has them)."""
    lam = np.abs(np.asarray(lam_g, float).ravel())
    rows = sorted(((float(lam[sl].max()), int((lam[sl] > 1e4).sum()), sl.stop - sl.start, name)
                   for name, sl in nlp.constraint_groups.items() if sl.stop > sl.start),
                  reverse=True)
    lines = ["   largest |multiplier| by constraint group (rows above 1e4 / rows):"]
    lines += [f"     {name:26s} {big:10.3e}  {n_big:4d} / {n}"
              for big, n_big, n, name in rows[:top]]
    return "\n".join(lines)


def stance_report(pred, nlp, x: np.ndarray, lam_g: np.ndarray, top: int) -> str:  # noqa: ANN001
    """The stance rows with the largest |multiplier|, labelled (``PointContact.stance_rows``:
    point, contact point, axis, once-imposed), and per loaded set, at the point where it is
    first loaded, the least singular value of its rows' Jacobian at the guess and at x."""
    contact = pred.contact
    q0, q = nlp.unpack(nlp.x0)["q"], nlp.unpack(x)["q"]
    loaded = contact.loaded(q0.shape[1])
    rows = contact.stance_rows(loaded, q0)
    sl = nlp.constraint_groups["contact_stance"]
    if len(rows) != sl.stop - sl.start:  # (the guess's q clipped to its bounds chose others)
        return "   the stance rows' labels do not match the NLP's rows"
    lam = np.asarray(lam_g, float).ravel()[sl]
    frame = [p.frame for p in contact.points]
    lines = ["   stance rows by |multiplier| (point, contact point, axis):"]
    for k in np.argsort(-np.abs(lam))[:top]:
        j, i, c, once = rows[k]
        lines.append(f"     {lam[k]: .3e}  {j:3d} {frame[i]} {'xyz'[c]}"
                     + (" (imposed once)" if once else ""))
    lines.append("   loaded sets where first loaded: least singular value at the guess / now")
    for group in contact.groups():
        idx = contact.group_indices(group)
        before: tuple[int, ...] = ()
        for j in range(loaded.shape[1]):
            on = tuple(i for i in idx if loaded[i, j])
            if on and on != before:
                kept = [(i, c) for jj, i, c, once in rows if jj == j and i in on and not once]
                least = [np.linalg.svd(contact.stance_jacobian(kept, qq[:, j]),
                                       compute_uv=False)[-1] for qq in (q0, q)]
                lines.append(f"     {j:3d} {'+'.join(frame[i] for i in on)}: "
                             f"{least[0]:.3g} / {least[1]:.3g}")
            before = on
    return "\n".join(lines)


# -- the Hessian by term -------------------------------------------------------------------
def _sym(T: sp.csc_matrix) -> sp.csc_matrix:
    return (T + T.T - sp.diags(T.diagonal())).tocsc()


def _dm_to_csc(m: ca.DM) -> sp.csc_matrix:
    sparsity = m.sparsity()
    rows, cols = sparsity.get_triplet()
    return sp.csc_matrix((np.asarray(m.nonzeros(), float), (rows, cols)), shape=m.shape)


def layout(nlp) -> tuple[dict, dict]:  # noqa: ANN001
    """Per unknown kind the (n, M) indices into x and scales (x = physical / scale)."""
    nx = nlp.x.shape[0]
    scale = nlp.unpack(np.ones(nx))
    index = nlp.unpack(np.arange(nx, dtype=float))
    idx, sc = {}, {}
    for name, s in scale.items():
        if isinstance(s, np.ndarray) and s.ndim == 2 and s.size:
            sc[name] = s
            idx[name] = np.rint(index[name] / s).astype(int)
    return idx, sc


def point_hessians(pred, nlp, x, lam_g) -> dict[str, sp.csc_matrix]:  # noqa: ANN001
    """``rnea``, ``contact_force``, ``passive`` in scaled x, assembled from per-point SX
    Hessians in physical units."""
    problem = pred.problem
    nv = problem.nv
    idx, sc = layout(nlp)
    parts = nlp.unpack(x)
    M = parts["q"].shape[1]
    dyn = nlp.constraint_groups["dynamics"]
    eom_scale = nlp.info["eom_scale_flat"][:nv]
    mu = np.asarray(lam_g[dyn]).reshape(M, nv).T / eom_scale[:, None]  # (nv, M), N m
    q, v, a = (ca.SX.sym(n, nv) for n in "qva")
    lam = ca.SX.sym("mu", nv)
    fcon = ca.SX.sym("f", pred.contact.n_controls)
    funcs = {"rnea": (ca.vertcat(q, v, a), ca.dot(lam, problem.dynamics(q, v, a)),
                      ("q", "v", "a")),
             "contact_force": (ca.vertcat(q, fcon),
                               -ca.dot(lam, pred.contact.generalized(q, fcon)),
                               ("q", "contact"))}
    if pred.passive is not None:
        funcs["passive"] = (ca.vertcat(q, v), -ca.dot(lam, pred.passive.model.function(q, v)),
                            ("q", "v"))
    nx = x.shape[0]
    out = {}
    for name, (z, expr, kinds) in funcs.items():
        H = ca.Function("h", [z, lam], [ca.hessian(expr, z)[0]])
        rows, cols, vals = [], [], []
        for j in range(M):
            zj = np.concatenate([parts[k][:, j] for k in kinds])
            ij = np.concatenate([idx[k][:, j] for k in kinds])
            dj = np.concatenate([sc[k][:, j] for k in kinds])
            Hj = np.asarray(H(zj, mu[:, j])) * dj[:, None] * dj[None, :]
            r, c = np.nonzero(Hj)
            rows.append(ij[r])
            cols.append(ij[c])
            vals.append(Hj[r, c])
        out[name] = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows),
                                                          np.concatenate(cols))),
                                  shape=(nx, nx))
    return out


def hessian_terms(pred, nlp, x, lam_x, lam_g) -> tuple[dict, dict]:  # noqa: ANN001
    """Every term of TERMS as a sparse (nx, nx) matrix in scaled x, and checks."""
    hess = nlp.info["hess_lag"]
    ng = nlp.g.shape[0]

    def lag(lam_f: float, mask: np.ndarray | None) -> sp.csc_matrix:
        lg = np.zeros(ng) if mask is None else np.where(mask, lam_g, 0.0)
        return _sym(_dm_to_csc(hess(x, ca.DM(0, 1), lam_f, lg)))

    groups = nlp.constraint_groups
    rows = np.arange(ng)

    def mask_of(names) -> np.ndarray:  # noqa: ANN001
        m = np.zeros(ng, bool)
        for n in names:
            if n in groups:
                m[groups[n]] = True
        return m

    terms: dict[str, sp.csc_matrix] = {"objective": lag(1.0, None)}
    pts = point_hessians(pred, nlp, x, lam_g)
    terms.update(pts)
    if "passive" not in terms:
        terms["passive"] = sp.csc_matrix((x.size, x.size))
    dyn = mask_of(["dynamics"])
    kin = mask_of(KINEMATIC_GROUPS)
    rest = ~(dyn | kin)
    terms["contact_kinematics"] = lag(0.0, kin)
    terms["others"] = lag(0.0, rest)
    H_dyn = lag(0.0, dyn)
    H_all = lag(1.0, np.ones(ng, bool))
    split = pts["rnea"] + pts["contact_force"] + terms["passive"]
    nrm = lambda A: float(abs(A).max()) if A.nnz else 0.0  # noqa: E731
    checks = {"dynamics_split_error": nrm(H_dyn - split), "dynamics_norm": nrm(H_dyn),
              "sum_error": nrm(H_all - sum(terms[t] for t in TERMS[:-1])),
              "hessian_norm": nrm(H_all)}
    del rows
    terms["barrier"] = barrier(nlp, x, lam_x, lam_g)
    return terms, checks


def barrier(nlp, x, lam_x, lam_g) -> sp.csc_matrix:  # noqa: ANN001
    """Σ_x + A_Iᵀ Σ_s A_I at (x, z, v): z, v split by sign from CasADi's lam_x, lam_g."""
    lbx, ubx = np.asarray(nlp.lbx, float), np.asarray(nlp.ubx, float)
    floor = 1e-9  # IPOPT pushes a start that far inside its bounds (warm_start_bound_push)
    zl, zu = np.maximum(-lam_x, 0.0), np.maximum(lam_x, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        sx = np.where(np.isfinite(lbx), zl / np.maximum(x - lbx, floor), 0.0) + \
            np.where(np.isfinite(ubx), zu / np.maximum(ubx - x, floor), 0.0)
    gfun = ca.Function("g", [nlp.x], [nlp.g])
    jfun = ca.Function("j", [nlp.x], [ca.jacobian(nlp.g, nlp.x)])
    g = np.asarray(gfun(x)).reshape(-1)
    lbg, ubg = np.asarray(nlp.lbg, float), np.asarray(nlp.ubg, float)
    ineq = lbg < ubg
    vl, vu = np.maximum(-lam_g, 0.0), np.maximum(lam_g, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ss = np.where(np.isfinite(lbg), vl / np.maximum(g - lbg, floor), 0.0) + \
            np.where(np.isfinite(ubg), vu / np.maximum(ubg - g, floor), 0.0)
    J = _dm_to_csc(jfun(x)).tocsr()
    AI = J[np.flatnonzero(ineq)]
    return (sp.diags(sx) + AI.T @ sp.diags(ss[ineq]) @ AI).tocsc()


#: per-point PSD projections tried by ``analyse`` (terms whose blocks are projected)
WHAT_IF = (("contact_kinematics",), ("rnea",), ("contact_kinematics", "rnea"),
           ("contact_kinematics", "rnea", "contact_force", "passive"))


def psd_blocks(H: sp.csc_matrix, blocks: list[np.ndarray]) -> sp.csc_matrix:
    """H with each diagonal block H[b, b] replaced by its PSD projection (negative
    eigenvalues set to 0); H is assumed block-diagonal over the blocks."""
    H = H.tolil(copy=True)
    for b in blocks:
        sub = H[b][:, b].toarray()
        sub = 0.5 * (sub + sub.T)
        if not np.any(sub):
            continue
        ev, U = np.linalg.eigh(sub)
        H[np.ix_(b, b)] = (U * np.maximum(ev, 0.0)) @ U.T
    return H.tocsc()


# -- the reduced matrix --------------------------------------------------------------------
def null_basis(nlp, x) -> tuple[np.ndarray, np.ndarray, dict]:  # noqa: ANN001
    """(free, Z): the unknowns IPOPT keeps (not fixed by their bounds) and an orthonormal
    basis of the null space of the equality rows' Jacobian in them."""
    lbx, ubx = np.asarray(nlp.lbx, float), np.asarray(nlp.ubx, float)
    free = np.flatnonzero(lbx < ubx)
    lbg, ubg = np.asarray(nlp.lbg, float), np.asarray(nlp.ubg, float)
    eq = np.flatnonzero(lbg == ubg)
    jfun = ca.Function("j", [nlp.x], [ca.jacobian(nlp.g, nlp.x)])
    J = _dm_to_csc(jfun(x)).tocsr()[eq][:, free].toarray()
    Q, R, _ = sla.qr(J.T, mode="full", pivoting=True)
    d = np.abs(np.diag(R))
    rank = int(np.sum(d > 1e-10 * d[0]))
    return free, Q[:, rank:], {"equality_rows": int(eq.size), "rank": rank,
                               "free_unknowns": int(free.size)}


def kind_of(nlp, nx: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # noqa: ANN001
    """Per unknown: kind name, row (DOF / force component) and point index (-1: none)."""
    idx, _ = layout(nlp)
    kind = np.full(nx, "other", dtype=object)
    row = np.full(nx, -1)
    point = np.full(nx, -1)
    for name, I in idx.items():
        for r in range(I.shape[0]):
            kind[I[r]] = name
            row[I[r]] = r
            point[I[r]] = np.arange(I.shape[1])
    return kind, row, point


def analyse(pred, nlp, x, lam_x, lam_g, top: int) -> dict:  # noqa: ANN001
    t0 = time.perf_counter()
    terms, checks = hessian_terms(pred, nlp, x, lam_x, lam_g)
    free, Z, info = null_basis(nlp, x)
    info.update(checks)
    info["null_space_dim"] = int(Z.shape[1])
    reduced = {}
    for t in TERMS:
        Ht = terms[t][free][:, free]
        reduced[t] = Z.T @ (Ht @ Z)
        reduced[t] = 0.5 * (reduced[t] + reduced[t].T)
    W = sum(reduced[t] for t in TERMS if t != "barrier")
    full = W + reduced["barrier"]
    out: dict[str, object] = {"info": info}
    spectra = {}
    for label, A in (("W+Sigma", full), ("W", W)):
        ev, U = np.linalg.eigh(A)
        neg = ev < 0
        spectra[label] = {"negative": int(neg.sum()), "min": float(ev[0]),
                          "most_negative": ev[:top].tolist()}
        if label == "W+Sigma":
            Uk = U[:, :top]
            contrib = {t: np.einsum("ik,ij,jk->k", Uk, reduced[t], Uk).tolist() for t in TERMS}
            Un = U[:, neg]
            neg_sum = {t: float(np.einsum("ik,ij,jk->", Un, reduced[t], Un)) for t in TERMS}
            out["contributions_most_negative"] = contrib
            out["contributions_sum_of_negative"] = neg_sum
            # where the most negative directions live
            kind, row, point = kind_of(nlp, x.size)
            Y = np.zeros((x.size, min(top, Uk.shape[1])))
            Y[free] = Z @ Uk
            w = Y**2
            where = []
            names = pred.skeleton.dof_names
            for k in range(w.shape[1]):
                share = {}
                for kd in set(kind):
                    share[kd] = float(w[kind == kd, k].sum())
                qsel = np.isin(kind, ["q", "v", "a"])
                dofs = np.bincount(row[qsel], w[qsel, k], minlength=len(names))
                best = np.argsort(dofs)[::-1][:4]
                pts = np.bincount(point[point >= 0], w[point >= 0, k])
                where.append({"kind_share": {a: round(b, 3) for a, b in sorted(
                    share.items(), key=lambda p: -p[1]) if b > 0.01},
                    "dofs": {names[i]: round(float(dofs[i]), 3) for i in best},
                    "points": np.argsort(pts)[::-1][:4].tolist()})
            out["directions"] = where
    # What if the per-point blocks of a term were replaced by their PSD projection?
    idx, _ = layout(nlp)
    M = idx["q"].shape[1]
    q_blocks = [idx["q"][:, j] for j in range(M)]
    qva_blocks = [np.concatenate([idx[k][:, j] for k in ("q", "v", "a")]) for j in range(M)]
    qf_blocks = [np.concatenate([idx[k][:, j] for k in ("q", "contact")]) for j in range(M)]
    qv_blocks = [np.concatenate([idx[k][:, j] for k in ("q", "v")]) for j in range(M)]
    blocks_of = {"contact_kinematics": q_blocks, "rnea": qva_blocks,
                 "contact_force": qf_blocks, "passive": qv_blocks}
    projected = {t: psd_blocks(terms[t], b) for t, b in blocks_of.items()}
    what_if = {}
    for variant in WHAT_IF:
        red = {t: reduced[t] for t in TERMS}
        for t in variant:
            Ht = projected[t][free][:, free]
            red[t] = Z.T @ (Ht @ Z)
            red[t] = 0.5 * (red[t] + red[t].T)
        ev = np.linalg.eigvalsh(sum(red.values()))
        what_if["+".join(variant)] = {"negative": int((ev < 0).sum()), "min": float(ev[0]),
                                      "sum_negative": float(ev[ev < 0].sum())}
    out["psd_what_if"] = what_if
    for t in TERMS:
        ev = np.linalg.eigvalsh(reduced[t])
        spectra[t] = {"negative": int((ev < -1e-9 * max(1, abs(ev).max())).sum()),
                      "min": float(ev[0]), "max": float(ev[-1])}
    out["spectra"] = spectra
    out["seconds"] = time.perf_counter() - t0
    return out


def report(label: str, meta: dict, res: dict, top: int) -> str:
    lines = [f"== {label}: {json.dumps(meta)[:200]}"]
    i = res["info"]
    lines.append(f"   {i['free_unknowns']} free unknowns, {i['equality_rows']} equality rows "
                 f"(rank {i['rank']}), null space {i['null_space_dim']}; checks: dynamics "
                 f"split error {i['dynamics_split_error']:.1e} of {i['dynamics_norm']:.1e}, sum "
                 f"error {i['sum_error']:.1e} of {i['hessian_norm']:.1e}")
    for key in ("W+Sigma", "W"):
        s = res["spectra"][key]
        lines.append(f"   Z'({key})Z: {s['negative']} negative eigenvalues, most negative "
                     + ", ".join(f"{e:.3g}" for e in s["most_negative"][:top]))
    lines.append("   each term alone, Z'H_tZ: " + "; ".join(
        f"{t} {res['spectra'][t]['negative']} neg (min {res['spectra'][t]['min']:.3g}, max "
        f"{res['spectra'][t]['max']:.3g})" for t in TERMS))
    c = res["contributions_most_negative"]
    lines.append(f"   {'eigenvalue':>10s} " + " ".join(f"{t[:13]:>13s}" for t in TERMS))
    for k in range(len(c["objective"])):
        lam = sum(c[t][k] for t in TERMS)
        lines.append(f"   {lam:>10.3g} " + " ".join(f"{c[t][k]:>13.3g}" for t in TERMS)
                     + f"   {res['directions'][k]['kind_share']} {res['directions'][k]['dofs']}"
                     f" points {res['directions'][k]['points']}")
    s = res["contributions_sum_of_negative"]
    lines.append(f"   {'sum(neg)':>10s} " + " ".join(f"{s[t]:>13.3g}" for t in TERMS))
    for name, w in res["psd_what_if"].items():
        lines.append(f"   per-point blocks of {name} made PSD: {w['negative']} negative "
                     f"eigenvalues, min {w['min']:.3g}, sum {w['sum_negative']:.3g}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/walk.yaml")
    ap.add_argument("--at", default="library,cold5",
                    help="comma-separated iterates: library, coldK (K IPOPT iterations), heldK "
                    "(the cold walk's held stage after K iterations)")
    ap.add_argument("--top", type=int, default=8)
    ap.add_argument("--probe", help="a bench_walk.py --probe for the NLPs built here, e.g. "
                    "in-order-rows (the previous version's stance rows)")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    if args.probe:
        sys.path.insert(0, str(ROOT / "scripts"))
        import bench_walk

        bench_walk.apply_probe(args.probe, None, None, 0.0)
    cfg = load_config(ROOT / args.config if not Path(args.config).is_absolute()
                      else Path(args.config))
    results = {}
    for at in args.at.split(","):
        pred = walk.build(cfg, None, log=None)
        if at == "library":
            nlp, x, lx, lg, meta = library_iterate(pred)
        elif at.startswith("cold"):
            nlp, x, lx, lg, meta = cold_iterate(pred, cfg, int(at[4:]))
        elif at.startswith("held"):
            pred, nlp, x, lx, lg, meta = held_iterate(pred, cfg, int(at[4:]))
        else:
            ap.error(f"--at: unknown iterate {at!r}")
        res = analyse(pred, nlp, x, np.asarray(lx, float), np.asarray(lg, float), args.top)
        res["meta"] = meta
        results[at] = res
        print(report(at, meta, res, args.top), flush=True)
        print(multiplier_report(nlp, lg, args.top), flush=True)
        print(stance_report(pred, nlp, x, lg, args.top), flush=True)
    if args.json:
        args.json.write_text(json.dumps(results))
    print(json.dumps({k: {"negative": v["spectra"]["W+Sigma"]["negative"],
                          "min": v["spectra"]["W+Sigma"]["min"],
                          "sum_of_negative": v["contributions_sum_of_negative"]}
                      for k, v in results.items()}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
