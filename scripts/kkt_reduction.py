"""What the walk's KKT factorization would cost with fewer unknowns per point.

Usage::

    OMP_NUM_THREADS=1 python scripts/kkt_reduction.py [--config configs/walk.yaml]
        [--nodes 12,24] [--iterations 3] [--repeat 2] [--json out.json]

Issue 10 names two reformulations that shrink the KKT system IPOPT factorizes at every
iteration: *the torques eliminated* (only the unactuated rows of the equations of motion
stay constraints; τ = ID(q, v, a) − τ_pass − Jᵀf is an expression) and *compressed
Hermite–Simpson* (the midpoint states q_m, v_m eliminated through the Hermite condition).
Both eliminate unknowns E through equality rows R that are linear in them with a
nonsingular square block J_RE (the EOM rows' −I on τ, the Hermite rows' I on x_m), so
Newton's step of the reduced NLP is the full one's with E = T y, T = −J_RE⁻¹ J_Ry:

    W_r = Pᵀ W P,   A_r = A_other P,   P = [I; T],

exactly, at any iterate (the rows being linear in E, their curvature is in W already;
``--check`` compares the two Newton steps). So the reduced KKT matrices can be formed at a
real iterate of the walk and factorized by the same MUMPS, with IPOPT's options, before
writing the reduced transcription. Their patterns are the structural ones (the products'
patterns, every entry the derivatives can have, not only those nonzero at the iterate: the
numerical pattern alone predicted a compressed form 1.7x faster, which the transcription
did not give; the structural one predicts what it gives). Each matrix
is posed to IPOPT as a QP (Hessian W or W_r; the equality rows; the inequality rows with
their slacks; the unknowns' bounds where the NLP has them, so that IPOPT adds the same
barrier diagonal), solved for a few iterations, and its numerical factorizations timed
(IPOPT's timing statistics over the count of "Calling MUMPS-2" in its log). The rows kept
and the factor's size (MUMPS INFO(9), from the same log) are reported with the time.

Variants: ``full`` (the walk's KKT as IPOPT sees it), ``tau`` (τ eliminated; its bounds
dropped: no torque of the walk comes near its limit), ``tau+bounds`` (τ eliminated, its
bounds kept as inequality rows on T y), ``midpoint`` (compressed Hermite–Simpson) and
``tau+midpoint``. The iterate: at the shipped mesh the library entry with its multipliers;
at another mesh the entry resampled, after ``--iterations`` IPOPT iterations of that NLP.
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
sys.path.insert(0, str(ROOT / "scripts"))

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402
from curvature_walk import _dm_to_csc, _stopped, _sym, layout, library_iterate  # noqa: E402

from predyn.config import load_config  # noqa: E402
from predyn.solve.stats import factorization_wall, log_options, parse_ipopt_log  # noqa: E402
from predyn.tasks.walk import library as gait_library  # noqa: E402
from predyn.tasks.walk import run as walk  # noqa: E402

VARIANTS = ("full", "tau", "tau+bounds", "midpoint", "tau+midpoint")


@dataclasses.dataclass
class KKT:
    """One KKT system's pieces, in the scaled unknowns IPOPT sees (fixed ones removed)."""

    W: sp.csc_matrix          # Hessian of the Lagrangian (symmetric, both triangles)
    A: sp.csr_matrix          # constraint Jacobian
    lbg: np.ndarray
    ubg: np.ndarray
    bounded: np.ndarray       # unknowns with a finite bound (IPOPT adds their barrier term)

    @property
    def shape(self) -> tuple[int, int, int]:
        eq = int(np.sum(self.lbg == self.ubg))
        return self.W.shape[0], eq, self.lbg.size - eq


def walk_kkt(pred, nlp, x: np.ndarray, lam_g: np.ndarray) -> tuple[KKT, dict]:  # noqa: ANN001
    """The KKT pieces at (x, λ) and the index sets the eliminations need."""
    hess = nlp.info["hess_lag"]
    W = _sym(_dm_to_csc(hess(x, ca.DM(0, 1), 1.0, lam_g)))
    A = _dm_to_csc(nlp.info["jac_g"](x, ca.DM(0, 1))[1]).tocsr()
    lbx, ubx = np.asarray(nlp.lbx, float), np.asarray(nlp.ubx, float)
    free = np.flatnonzero(lbx < ubx)
    new = np.full(x.size, -1)
    new[free] = np.arange(free.size)
    bounded = np.isfinite(lbx[free]) | np.isfinite(ubx[free])
    kkt = KKT(W[free][:, free].tocsc(), A[:, free].tocsr(), np.asarray(nlp.lbg, float),
              np.asarray(nlp.ubg, float), bounded)
    idx, _ = layout(nlp)
    groups = nlp.constraint_groups
    nv = pred.problem.nv
    M = idx["q"].shape[1]
    dyn = np.arange(groups["dynamics"].start, groups["dynamics"].stop).reshape(M, nv)
    actuated = np.asarray(pred.problem.actuated, int)
    sets = {
        "tau": (new[idx["tau"].reshape(-1)], dyn[:, actuated].reshape(-1)),
        "midpoint": (new[np.concatenate([idx["q"][:, 1::2].reshape(-1),
                                         idx["v"][:, 1::2].reshape(-1)])],
                     np.concatenate([np.arange(groups[g].start, groups[g].stop)
                                     for g in ("midpoint_q", "midpoint_v")])),
    }
    for name, (E, _) in sets.items():
        if np.any(E < 0):
            raise SystemExit(f"{name}: some of the unknowns to eliminate are fixed by their "
                             "bounds")
    return kkt, sets


def eliminate(kkt: KKT, E: np.ndarray, R: np.ndarray, keep_bounds_as_rows: bool,
              with_map: bool = False) -> tuple:
    """The KKT of the NLP with unknowns E eliminated through rows R (module docstring).
    Returns it and the old index of each kept unknown (and P and the order of P's rows,
    with ``with_map``)."""
    n = kkt.W.shape[0]
    Y = np.setdiff1d(np.arange(n), E)
    A = kkt.A
    J_RE = A[R][:, E].tocsc()
    J_Ry = A[R][:, Y].tocsc()
    if J_RE.shape[0] != J_RE.shape[1]:
        raise SystemExit(f"elimination: {J_RE.shape[0]} rows for {J_RE.shape[1]} unknowns")
    diag = J_RE.diagonal()
    off = J_RE - sp.diags(diag)
    if off.nnz and abs(off).max() > 0:
        T = -spla.spsolve(J_RE, J_Ry).tocsr()
        T_pattern = _pattern(T)
    else:
        T = (-sp.diags(1.0 / diag) @ J_Ry).tocsr()
        T_pattern = _pattern(J_Ry)
    order = np.concatenate([Y, E])
    P = sp.vstack([sp.identity(Y.size, format="csr"), T]).tocsr()
    W = kkt.W[order][:, order]
    others = np.setdiff1d(np.arange(A.shape[0]), R)
    # Structural patterns, as the reduced transcription's derivatives would have them (the
    # Hessian and Jacobian at an iterate hold zeros where a multiplier or a value is zero
    # now, which scipy's products drop): the pattern products plus the values.
    Pp = sp.vstack([sp.identity(Y.size, format="csr"), T_pattern]).tocsr()
    W_r = _on_pattern(P.T @ W @ P, Pp.T @ _pattern(W) @ Pp).tocsc()
    A_o = A[others][:, order]
    A_r = _on_pattern(A_o @ P, _pattern(A_o) @ Pp).tocsr()
    lbg, ubg = kkt.lbg[others], kkt.ubg[others]
    bounded = kkt.bounded[Y]
    if keep_bounds_as_rows:
        rows = np.flatnonzero(kkt.bounded[E])
        A_r = sp.vstack([A_r, T[rows]]).tocsr()
        lbg = np.concatenate([lbg, -np.ones(rows.size)])
        ubg = np.concatenate([ubg, np.ones(rows.size)])
    out = KKT(W_r, A_r, lbg, ubg, bounded)
    return (out, Y, P, order) if with_map else (out, Y)


def _pattern(A: sp.spmatrix) -> sp.csr_matrix:
    """A's stored entries (structural zeros included) as ones."""
    A = sp.csr_matrix(A, copy=True)
    A.data = np.ones_like(A.data)
    return A


#: the value given to a structural entry that is zero at the iterate (scipy drops exact
#: zeros from sums and products; this keeps the entry, and is nothing next to O(1) values)
_STRUCTURAL_ZERO = 1e-30


def _on_pattern(values: sp.spmatrix, pattern: sp.spmatrix) -> sp.spmatrix:
    """``values`` on the union of its entries and ``pattern``'s."""
    return values + _STRUCTURAL_ZERO * pattern


def variant(kkt: KKT, sets: dict, name: str) -> KKT:
    """The KKT of one of VARIANTS: the eliminations of ``name`` ("tau", "midpoint", joined
    by "+"; "+bounds" keeps the torques' bounds as rows) applied in turn, each set's
    unknowns and rows found again in the system the previous one left."""
    if name == "full":
        return kkt
    out = kkt
    index = np.arange(kkt.W.shape[0])  # current position of each original unknown, -1 gone
    rows = np.arange(kkt.A.shape[0])
    for part in name.split("+"):
        if part == "bounds":
            continue
        E0, R0 = sets[part]
        E = index[E0]
        pos = {r: k for k, r in enumerate(rows)}
        R = np.array([pos[r] for r in R0])
        out, Y = eliminate(out, E, R, keep_bounds_as_rows="bounds" in name and part == "tau")
        new_index = np.full(index.size, -1)
        new_index[Y] = np.arange(Y.size)
        index = np.where(index >= 0, new_index[np.maximum(index, 0)], -1)
        # (the bounds' rows, appended, are never a later elimination's: "+bounds" ends a name)
        rows = np.concatenate([rows[np.setdiff1d(np.arange(rows.size), R)],
                               np.full(out.A.shape[0] - rows.size + R.size, -1)])
    return out


def newton_check(kkt: KKT, E: np.ndarray, R: np.ndarray, sigma: float = 1.0) -> float:
    """Largest difference between the full and the reduced Newton step in the kept unknowns,
    relative to the step's largest entry: rounding when the reduction is exact (1e-8 on the
    walk's ill-conditioned KKT, 1e-12 on a small one). Both systems
    are regularized alike (W + σI, the inequality rows' block −I for their slacks), and the
    eliminated rows' residuals are zero, so that the full step's E part is T times its y
    part; then Pᵀ A_Rᵀ = 0 drops those rows' multipliers from the reduced system."""
    n, m = kkt.W.shape[0], kkt.A.shape[0]
    reg = dataclasses.replace(kkt, W=(kkt.W + sigma * sp.identity(n)).tocsc())
    red, Y, P, order = eliminate(reg, E, R, keep_bounds_as_rows=False, with_map=True)
    rng = np.random.default_rng(1)
    rhs = rng.standard_normal(n + m)
    rhs[n + R] = 0.0
    d = np.where(kkt.lbg == kkt.ubg, 0.0, -1.0)
    K = sp.bmat([[reg.W, kkt.A.T], [kkt.A, sp.diags(d)]]).tocsc()
    full = spla.spsolve(K, rhs)[:n]
    others = np.setdiff1d(np.arange(m), R)
    K_r = sp.bmat([[red.W, red.A.T], [red.A, sp.diags(d[others])]]).tocsc()
    step = spla.spsolve(K_r, np.concatenate([P.T @ rhs[:n][order], rhs[n + others]]))
    return float(np.max(np.abs(step[:Y.size] - full[Y])) / np.max(np.abs(full)))


def _to_dm(A: sp.spmatrix) -> ca.DM:
    A = sp.csc_matrix(A)
    A.sum_duplicates()
    A.sort_indices()
    return ca.DM(ca.Sparsity(A.shape[0], A.shape[1], A.indptr.tolist(), A.indices.tolist()),
                 A.data.tolist())


def factorize(kkt: KKT, iterations: int, options: dict) -> dict:
    """IPOPT on the QP of this KKT for a few iterations: its factorizations, timed."""
    n = kkt.W.shape[0]
    m = kkt.A.shape[0]
    Hs = _to_dm(sp.triu(kkt.W))  # IPOPT's hess_lag returns the upper triangle
    As = _to_dm(kkt.A)
    Wfull = _to_dm(kkt.W)
    rng = np.random.default_rng(0)
    g = rng.standard_normal(n)
    lbx = np.where(kkt.bounded, -1.0, -np.inf)
    ubx = np.where(kkt.bounded, 1.0, np.inf)
    # The QP as an NLP whose derivatives are the given matrices (no AD of a large quadratic
    # form): f = x'Wx/2 + g'x, c = A x.
    x = ca.MX.sym("x", n)
    p = ca.MX.sym("p", 0)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", m)
    f = 0.5 * ca.dot(x, ca.mtimes(ca.MX(Wfull), x)) + ca.dot(ca.DM(g), x)
    c = ca.mtimes(ca.MX(As), x)
    jac_g = ca.Function("nlp_jac_g", [x, p], [c, ca.MX(As)], ["x", "p"], ["g", "jac_g_x"])
    hess_lag = ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [lam_f * ca.MX(Hs)],
                           ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
    with tempfile.TemporaryDirectory() as tmp:
        logf = Path(tmp) / "ipopt.log"
        opts = {"max_iter": iterations, "print_level": 0, "sb": "yes",
                **options, **log_options(logf)}
        solver = ca.nlpsol("qp", "ipopt", {"x": x, "f": f, "g": c},
                           {"ipopt": opts, "print_time": False, "error_on_fail": False,
                            "jac_g": jac_g, "hess_lag": hess_lag})
        lbg = np.where(kkt.lbg == kkt.ubg, 0.0, np.where(np.isfinite(kkt.lbg), -1.0, -np.inf))
        ubg = np.where(kkt.lbg == kkt.ubg, 0.0, np.where(np.isfinite(kkt.ubg), 1.0, np.inf))
        t0 = time.perf_counter()
        solver(lbg=lbg, ubg=ubg, lbx=lbx, ubx=ubx, x0=np.zeros(n))
        wall = time.perf_counter() - t0
        text = logf.read_text()
    parsed = parse_ipopt_log(text)
    fact = factorization_wall(parsed["timing"])
    count = parsed["numeric_factorizations"]
    return {"numeric_factorizations": count, "factorization_wall_s": fact,
            "s_per_factorization": None if not count or fact is None else fact / count,
            "factor_doubles": parsed["factor_doubles"], "qp_wall_s": wall}


def iterate_at(cfg, nodes: int, iterations: int):  # noqa: ANN001, ANN201
    shipped = cfg.transcription.nodes
    if nodes != shipped:
        cfg = cfg.model_copy(update={"transcription": cfg.transcription.model_copy(
            update={"nodes": nodes, "first_nodes": None})})
    pred = walk.build(cfg, None, log=None)
    if nodes == shipped:
        nlp, x, lx, lg, meta = library_iterate(pred)
        return pred, nlp, x, lg, meta
    gait = gait_library.nearest(pred)
    nlp = pred.study.transcription.transcribe(pred.problem,
                                              gait_library.library_guess(pred, gait))
    nlp, x, lx, lg, meta = _stopped(pred, nlp, iterations)
    return pred, nlp, np.asarray(x, float), np.asarray(lg, float), meta


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/walk.yaml")
    ap.add_argument("--nodes", default="12,24")
    ap.add_argument("--iterations", type=int, default=3,
                    help="IPOPT iterations of each QP (and of the resampled NLP at a "
                    "mesh other than the shipped one)")
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--repeat", type=int, default=1, help="QP solves per variant (median)")
    ap.add_argument("--check", action="store_true",
                    help="check each single elimination against the full Newton step")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    cfg = load_config(ROOT / args.config if not Path(args.config).is_absolute()
                      else Path(args.config))
    options = dict(walk.WALK_IPOPT_OPTIONS)
    results = []
    print(f"{'mesh':>4s} {'variant':>13s} {'unknowns':>8s} {'eq':>6s} {'ineq':>6s} "
          f"{'nnz W':>8s} {'nnz A':>8s} {'fact':>4s} {'s/fact':>7s} {'ratio':>6s} "
          f"{'factor (M doubles)':>18s}", flush=True)
    for nodes in (int(s) for s in args.nodes.split(",")):
        pred, nlp, x, lg, meta = iterate_at(cfg, nodes, args.iterations)
        t0 = time.perf_counter()
        kkt, sets = walk_kkt(pred, nlp, x, lg)
        print(f"({nodes} intervals: the KKT pieces in {time.perf_counter() - t0:.1f} s)",
              file=sys.stderr, flush=True)
        if args.check:
            for part, (E, R) in sets.items():
                print(f"({part}: reduced Newton step vs full, relative difference "
                      f"{newton_check(kkt, E, R):.1e})", flush=True)
        base = None
        for name in args.variants.split(","):
            t0 = time.perf_counter()
            k = variant(kkt, sets, name)
            print(f"({name}: formed in {time.perf_counter() - t0:.1f} s)", file=sys.stderr,
                  flush=True)
            runs = [factorize(k, args.iterations, options) for _ in range(args.repeat)]
            per = sorted(r["s_per_factorization"] for r in runs
                         if r["s_per_factorization"] is not None)
            spf = per[len(per) // 2] if per else None
            if name == "full":
                base = spf
            n, eq, ineq = k.shape
            row = {"nodes": nodes, "variant": name, "unknowns": n, "equalities": eq,
                   "inequalities": ineq, "nnz_W": int(sp.tril(k.W).nnz),
                   "nnz_A": int(k.A.nnz), "s_per_factorization": spf,
                   "ratio_to_full": None if not (spf and base) else spf / base,
                   "runs": runs, "iterate": meta if name == "full" else None}
            results.append(row)
            doubles = runs[0]["factor_doubles"]
            print(f"{nodes:4d} {name:>13s} {n:8d} {eq:6d} {ineq:6d} {row['nnz_W']:8d} "
                  f"{row['nnz_A']:8d} {runs[0]['numeric_factorizations']:4d} "
                  f"{spf if spf is not None else float('nan'):7.3f} "
                  f"{row['ratio_to_full'] or float('nan'):6.2f} "
                  f"{(doubles or 0) / 1e6:18.1f}", flush=True)
    if args.json:
        args.json.write_text(json.dumps(results, default=str))
    print(json.dumps({"kkt_reduction": [{k: r[k] for k in ("nodes", "variant", "unknowns",
                                                            "s_per_factorization",
                                                            "ratio_to_full")}
                                        for r in results]}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
