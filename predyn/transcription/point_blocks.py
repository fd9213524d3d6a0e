r"""Derivatives of an NLP assembled from the per-point derivatives of its mapped functions.

A transcription evaluates each per-point function (inverse dynamics, contact forces, passive
moments, frame positions) at all collocation points through one CasADi ``map`` of an SX
function; the rest of the NLP is light (selections, scalings, sums, products). CasADi's own
Jacobian of such an MX graph pushes as many forward directions through every mapped call as
the colouring of the whole NLP needs (28-31 on the sagittal walk), and such a directional
sweep of an SX function costs several times its Jacobian. Here each mapped call's outputs
:math:`y_c = F_c(u_c(x))` are lifted out of the graph, :math:`g = G(x, y)`, and

.. math::

    \frac{dg}{dx} = G_x + G_y \, D \, U, \qquad D = \mathrm{blockdiag}_c(D_c),
    \quad U = \frac{du}{dx},

where :math:`D_c` holds the per-point Jacobians :math:`\partial F_c / \partial u` at the
:math:`M` points on its diagonal (one SX function of the point, mapped) and :math:`G` and
:math:`u` are the light graph, which CasADi differentiates. The Hessian of the Lagrangian
:math:`\Lambda = \lambda_f f + \lambda_g^T g` likewise, with :math:`z = (x, y)`:

.. math::

    \nabla^2_x \Lambda = Z^T \Lambda_{zz} Z + U^T B U, \qquad Z = \begin{bmatrix} I \\ D U
    \end{bmatrix},

:math:`B` holding the per-point Hessians of :math:`\mu_c^T F_c(u)` with
:math:`\mu_c = \partial \Lambda / \partial y_c` at each point. The second formula needs the
call inputs :math:`u(x)` to be linear in :math:`x` (so that :math:`\nabla^2 u = 0`), which is
checked. Both are the matrices CasADi computes, to rounding (tested). The per-point
Jacobian is the function's own, so the inverse dynamics' analytical derivatives
(:func:`predyn.dynamics.inverse_dynamics`) set its pattern; the per-point Hessian is CasADi's
AD of the SX graph (the analytical Jacobian differentiated once more costs far more
operations on human55: 17 times).

The per-point derivatives depend on the model alone (not on the mesh or the task), so they
can be compiled to C once per machine (:func:`predyn.dynamics.codegen.compile_function`,
cached on disk): ``compiled="always"`` does, ``"auto"`` does when an NLP's per-point
derivatives total at most :data:`AUTO_COMPILE_MAX_INSTRUCTIONS` SX instructions (gcc takes
~0.3 s per 1000 at -O1, a fifth of that at -O0, which functions above
:data:`COMPILE_O1_MAX_INSTRUCTIONS` get; the sagittal walk's 14.7 k compile in ~3 s,
human55's 485 k in ~35 s) and otherwise uses the libraries the cache already has (one run
with ``"always"`` fills it); ``"never"`` evaluates them in CasADi's SX virtual machine.
Compiled, a per-point Hessian of the inverse dynamics runs 5-8 times faster (sagittal 4.0
-> 0.53 ms over 101 points, human55 49 -> 8.8 ms over 25 at -O0;
``scripts/bench_nlp_functions.py --per-point``).

Only calls of a ``map`` of one SX function with dense inputs are lifted (y holds each
output's nonzeros); other calls stay in the light graph. A call whose inputs depend on
another lifted call's outputs is not handled: the functions return None and CasADi's own
derivatives are used.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import casadi as ca
import numpy as np

from predyn.built_once import BuiltOnce
from predyn.dynamics.codegen import CompilationError, compile_function

#: When the per-point derivatives are compiled to C (module docstring).
CompilePolicy = Literal["auto", "always", "never"]
COMPILE_POLICIES: tuple[str, ...] = ("auto", "always", "never")
#: ``"auto"`` compiles an NLP's per-point derivatives when they total at most this many SX
#: instructions: a few seconds of gcc, once per machine (the sagittal walk's 14.7 k: ~3 s).
AUTO_COMPILE_MAX_INSTRUCTIONS = 20_000
#: Version of how the per-point derivatives are built from their base function: part of the
#: compiled libraries' cache key (with the base's serialization and CasADi's version), so a
#: change to _point_jacobian or _point_hessian must raise it.
PER_POINT_FORMAT = 1
#: Functions above this many SX instructions are compiled with gcc -O0 instead of -O1:
#: human55's per-point Hessian of the inverse dynamics (327 k) takes 23 s instead of 99 s
#: to compile and runs ~2x slower (8.8 against 4.1 ms over 25 points; 49-52 ms in the SX
#: machine; ``scripts/bench_nlp_functions.py configs/walk.yaml --per-point [--all-O1]`` on an
#: empty cache), which pays back the ~76 s saved only after thousands of iterations.
COMPILE_O1_MAX_INSTRUCTIONS = 50_000
#: gcc's time per SX instruction (s) at -O1 and -O0, measured on the walks' functions: the
#: estimate the compile message gives.
COMPILE_S_PER_INSTRUCTION = {"-O1": 3.2e-4, "-O0": 7e-5}


@dataclass
class _Call:
    """One lifted call ``outputs = function(*inputs)`` of a map of ``base`` over ``points``."""

    function: ca.Function
    base: ca.Function
    points: int
    inputs: list[ca.MX]
    outputs: list[ca.MX]


@dataclass
class _Lifted:
    """The graph with the calls' outputs replaced by one symbol ``y`` (their nonzeros
    stacked)."""

    calls: list[_Call]
    x: ca.MX
    y: ca.MX
    exprs: list[ca.MX]      # the expressions as functions of (x, y)
    u: ca.MX                # the calls' inputs, vec'd and stacked, as a function of x


def _liftable(node: ca.MX) -> _Call | None:
    f = node.which_function()
    if not f.is_a("Map"):
        return None
    inner = f.find_functions()
    if len(inner) != 1 or not inner[0].is_a("SXFunction"):
        return None
    base = inner[0]
    if base.size2_in(0) == 0 or f.size2_in(0) % base.size2_in(0):
        return None
    points = f.size2_in(0) // base.size2_in(0)
    for i in range(base.n_in()):  # no reduced inputs, all dense
        if (f.size_in(i) != (base.size1_in(i), base.size2_in(i) * points)
                or not base.sparsity_in(i).is_dense()):
            return None
    return _Call(f, base, points, [node.dep(i) for i in range(node.n_dep())],
                 [node.get_output(i) for i in range(f.n_out())])


def _lift(x: ca.MX, exprs: list[ca.MX]) -> _Lifted | None:
    graph = ca.Function("graph", [x], exprs, {"allow_free": True})
    calls = [c for k in range(graph.n_instructions()) if graph.instruction_id(k) == ca.OP_CALL
             for c in [_liftable(graph.instruction_MX(k))] if c is not None]
    if not calls:
        return None
    outputs = [o for c in calls for o in c.outputs]
    sizes = [o.nnz() for o in outputs]
    y = ca.MX.sym("y", int(sum(sizes)))
    parts = ca.vertsplit(y, np.concatenate([[0], np.cumsum(sizes)]).astype(int).tolist())
    shaped = [ca.MX(o.sparsity(), p) for p, o in zip(parts, outputs, strict=True)]
    lifted = ca.graph_substitute(exprs, outputs, shaped)
    u = ca.vertcat(*[ca.vec(i) for c in calls for i in c.inputs])
    u = ca.graph_substitute([u], outputs, shaped)[0]
    if ca.depends_on(u, y):
        return None  # nested calls
    return _Lifted(calls, x, y, lifted, u)


def _block_diagonal(values: ca.MX, pattern: ca.Sparsity, rows: list[int], cols: list[int],
                    points: int) -> ca.MX:
    """The matrix whose point-j block is point j's ``pattern``-shaped block of ``values``.

    ``values`` (R x C*M) holds the M per-point matrices side by side (a mapped function's
    output); their rows fall into groups of ``rows`` sizes, their columns into groups of
    ``cols`` sizes (the stacked outputs and inputs of the per-point function). The result is
    ordered as the mapped function's outputs' stacked nonzeros (rows) and inputs' stacked
    vecs (columns): group a's entry k at point j sits at offset_a M + k + n_a j.
    """
    M = points
    r, c = (np.asarray(v, dtype=np.int64) for v in pattern.get_triplet())
    nnz = r.size

    def place(idx: np.ndarray, sizes: list[int]) -> np.ndarray:  # (M, nnz) global indices
        edges = np.concatenate([[0], np.cumsum(sizes)])
        group = np.searchsorted(edges, idx, side="right") - 1
        n, off = np.asarray(sizes)[group], edges[group]
        return off * M + (idx - off) + np.outer(np.arange(M), n)

    gr, gc = place(r, rows).ravel(), place(c, cols).ravel()
    src = (np.arange(nnz)[None, :] + nnz * np.arange(M)[:, None]).ravel()
    sp, mapping = ca.Sparsity.triplet(int(sum(rows)) * M, int(sum(cols)) * M, gr.tolist(),
                                      gc.tolist(), True)
    order = np.empty(src.size, dtype=np.int64)
    order[np.asarray(mapping, dtype=np.int64)] = src
    # (nz[...] of a row vector, a per-point function of one row, is a row vector)
    return ca.MX(sp, ca.vec(values.nz[order.tolist()])) if src.size else ca.MX(sp)


@dataclass(frozen=True)
class _PerPoint:
    """A per-point derivative of ``base``: ``function`` (SX, of one point) and the sparsity
    of its output, whose rows and columns fall into groups of ``rows`` and ``cols`` sizes."""

    base: ca.Function  # held, so that the cache's key (its address) stays its own
    function: ca.Function
    pattern: ca.Sparsity
    rows: list[int]
    cols: list[int]


#: per-point derivatives built in this process, by (kind, the base function's address):
#: a model's functions are built once (predyn.dynamics.inverse_dynamics reuses its Function),
#: and the walk's NLPs of one model (its mesh refinement, a sweep's points) share them
_BUILT: BuiltOnce[_PerPoint] = BuiltOnce(32)


def _cached(kind: str, base: ca.Function, build) -> _PerPoint:  # noqa: ANN001 - a builder
    # (each entry holds its base, so no other function can take over that address)
    return _BUILT.get((kind, hash(base)), lambda: build(base))


@dataclass(frozen=True)
class _Compiled:
    """``per_point``'s function as a loaded C library (``function``), or None where the
    compiler failed or (``built`` False) the cache had no library (then the SX function
    serves)."""

    per_point: _PerPoint  # held, so that the cache's key (its base's address) stays its own
    function: ca.Function | None
    built: bool = True


#: the compiled per-point derivatives loaded in this process, by (kind, base's address)
_LOADED: BuiltOnce[_Compiled] = BuiltOnce(32)
#: why per-point derivatives were not compiled, as told (a machine without gcc, a cache
#: without a model's libraries: one line, not one per function)
_FAILURES_TOLD: set[str] = set()
#: :data:`_FAILURES_TOLD`'s reason for libraries too large to compile on the way, not cached
_NOT_CACHED = "not in the cache"


#: sha256 of each base function's serialization, by its address (the pair holds the base)
_FINGERPRINTS: BuiltOnce[tuple[ca.Function, str]] = BuiltOnce(32)


def _library_key(kind: str, pp: _PerPoint) -> str:
    """What a per-point derivative's code follows from: its kind, how it is built
    (:data:`PER_POINT_FORMAT`), CasADi's version and the base function (serialized: ~0.1 s
    for human55's inverse dynamics, so once per base)."""
    _, base = _FINGERPRINTS.get(hash(pp.base), lambda: (
        pp.base, hashlib.sha256(pp.base.serialize().encode()).hexdigest()))
    return f"{kind} format {PER_POINT_FORMAT} casadi {ca.__version__} base {base}"


def _compile(kind: str, pp: _PerPoint, report: Callable[[str], None] | None,
             build: bool = True) -> _Compiled:
    n = pp.function.n_instructions()
    opt = "-O1" if n <= COMPILE_O1_MAX_INSTRUCTIONS else "-O0"

    def announce(library: Path) -> None:
        if report is not None:
            report(f"[compile] {pp.function.name()} ({n} SX instructions) to C with gcc {opt}, "
                   f"once per machine (~{max(1, round(n * COMPILE_S_PER_INSTRUCTION[opt]))} "
                   f"s): {library}")

    try:
        t0 = time.perf_counter()
        # keyed by what the function follows from, not its C: generating the C of human55's
        # per-point Hessians only to look them up would take ~1.2 s in every process
        # (tagged by the function's size: a lookup that misses serializes nothing)
        f = compile_function(pp.function, derivative_order=0, on_build=announce,
                             key=lambda: _library_key(kind, pp), tag=f"{n}", build=build,
                             opt_level=opt)
        if f is None:  # not in the cache, and not to be compiled
            return _Compiled(pp, None, built=False)
        if report is not None and time.perf_counter() - t0 > 1.0:
            report(f"[compile] {pp.function.name()} done in {time.perf_counter() - t0:.0f} s")
    except (CompilationError, OSError) as exc:  # no compiler, or no writable cache
        reason = (str(exc).splitlines() or [type(exc).__name__])[0]
        if report is not None and reason not in _FAILURES_TOLD:  # (once per process)
            _FAILURES_TOLD.add(reason)
            report(f"[compile] {pp.function.name()} not compiled ({reason}); the per-point "
                   "derivatives run in CasADi's SX machine")
        return _Compiled(pp, None)
    if f.sparsity_out(0) != pp.function.sparsity_out(0):  # the library is not this function
        if report is not None:
            report(f"[compile] {pp.function.name()}: the cached library's output pattern "
                   "differs; it runs in CasADi's SX machine")
        return _Compiled(pp, None)
    return _Compiled(pp, f)


def _per_point_function(kind: str, pp: _PerPoint, compiled: bool | None,
                        report: Callable[[str], None] | None) -> ca.Function:
    """``pp``'s function: compiled (``compiled`` True: when the compiler works; None: when
    the cache has its library) or SX (False)."""
    if compiled is False:
        return pp.function
    key = (kind, hash(pp.base))
    c = _LOADED.get(key, lambda: _compile(kind, pp, report, build=bool(compiled)))
    if compiled and not c.built:  # only looked up in the cache before: compile it now
        c = _compile(kind, pp, report)
        _LOADED.put(key, c)
    if not c.built and report is not None and _NOT_CACHED not in _FAILURES_TOLD:
        # too large to compile on the way, and not in the cache: the user can fill it once
        _FAILURES_TOLD.add(_NOT_CACHED)
        report(f"[compile] {pp.function.name()} and the other per-point derivatives of this "
               "model are not compiled on this machine and run in CasADi's SX machine, 3-5x "
               "slower: `predyn model compile CONFIG` compiles them once")
    return c.function if c.function is not None else pp.function


def uses_compiled(*functions: ca.Function | None) -> bool:
    """Whether any of ``functions`` (an NLP's assembled ``jac_g``, ``hess_lag``) calls a
    compiled per-point function (a loaded C library)."""
    return any(inner.class_name() == "External" for f in functions if f is not None
               for inner in f.find_functions())


def _per_points(calls: list[_Call], hessian: bool) -> list[tuple[str, _PerPoint]]:
    """The per-point derivative functions the assembled derivatives of ``calls`` use."""
    out = [("jacobian", _cached("jacobian", c.base, _point_jacobian)) for c in calls]
    if hessian:
        out += [("hessian", _cached("hessian", c.base, _point_hessian)) for c in calls]
    return out


def compile_decision(calls_instructions: int, policy: str) -> bool | None:
    """Whether per-point derivatives of ``calls_instructions`` SX instructions in all are
    compiled under ``policy`` (:data:`COMPILE_POLICIES`): True (compile what the cache lacks),
    None (use only what the cache has) or False."""
    if policy not in COMPILE_POLICIES:
        raise ValueError(f"compiled: expected one of {COMPILE_POLICIES}, got {policy!r}")
    if policy == "auto":
        return True if calls_instructions <= AUTO_COMPILE_MAX_INSTRUCTIONS else None
    return policy == "always"


def _point_jacobian(base: ca.Function) -> _PerPoint:
    """The per-point Jacobian of ``base``'s outputs' nonzeros w.r.t. its stacked inputs.

    It is the function's own (``base.jacobian()``): a custom one where the function carries
    it (the inverse dynamics' analytical derivatives, 2-4 times fewer operations than AD of
    the RNEA), else CasADi's AD of its SX graph.
    """
    u = base.sx_in()
    blocks = base.jacobian().call([*u, *[ca.SX(*base.size_out(i))
                                         for i in range(base.n_out())]])
    rows, n_out = [], []
    for i in range(base.n_out()):
        J = ca.horzcat(*blocks[i * base.n_in():(i + 1) * base.n_in()])  # d vec(out_i) / dz
        nz = base.sparsity_out(i).find()  # y holds the output's nonzeros only
        rows.append(J[nz, :])
        n_out.append(len(nz))
    J = ca.vertcat(*rows)
    return _PerPoint(base, ca.Function(f"jac_{base.name()}", u, [J]), J.sparsity(), n_out,
                     [s.numel() for s in u])


def _point_hessian(base: ca.Function) -> _PerPoint:
    """The per-point Hessian of w^T (``base``'s outputs' nonzeros) w.r.t. its stacked
    inputs, a function of (inputs, w)."""
    u = base.sx_in()
    out = [ca.vec(o.nz[:]) for o in base.call(u)]  # each output's nonzeros, as y holds them
    z = ca.vertcat(*[ca.vec(s) for s in u])
    w = ca.SX.sym("w", int(sum(o.numel() for o in out)))
    H = ca.hessian(ca.dot(w, ca.vertcat(*out)), z)[0]
    n_in = [s.numel() for s in u]
    return _PerPoint(base, ca.Function(f"hess_{base.name()}", [*u, w], [H]), H.sparsity(),
                     n_in, n_in)


def _jacobian_blocks(call: _Call, u_values: list[ca.MX], compiled: bool | None = False,
                     report: Callable[[str], None] | None = None) -> ca.MX:
    """D_c: the call's per-point Jacobians on the diagonal (stacked outputs x inputs)."""
    jac = _cached("jacobian", call.base, _point_jacobian)
    fun = _per_point_function("jacobian", jac, compiled, report)
    return _block_diagonal(fun.map(call.points)(*u_values), jac.pattern, jac.rows,
                           jac.cols, call.points)


def _hessian_blocks(call: _Call, u_values: list[ca.MX], weights: ca.MX,
                    compiled: bool | None = False,
                    report: Callable[[str], None] | None = None) -> ca.MX:
    """B_c: the per-point Hessians of weights_j^T F(u_j) on the diagonal (inputs x inputs);
    ``weights`` is the call's part of dLambda/dy (its outputs' nonzeros stacked)."""
    hess = _cached("hessian", call.base, _point_hessian)
    fun = _per_point_function("hessian", hess, compiled, report)
    n_out = [call.base.nnz_out(i) for i in range(call.base.n_out())]
    # dLambda/dy holds output a's point j at offset_a M + k + n_a j: per point, stacked
    W = ca.vertcat(*[ca.reshape(p, n, call.points) for p, n in zip(
        ca.vertsplit(weights, (np.concatenate([[0], np.cumsum(n_out)]) * call.points)
                     .astype(int).tolist()), n_out, strict=True)])
    return _block_diagonal(fun.map(call.points)(*u_values, W), hess.pattern,
                           hess.rows, hess.cols, call.points)


def _split_inputs(call: _Call, u: ca.MX) -> list[ca.MX]:
    sizes = [i.numel() for i in call.inputs]
    parts = ca.vertsplit(u, np.concatenate([[0], np.cumsum(sizes)]).astype(int).tolist())
    return [ca.reshape(p, i.shape[0], i.shape[1]) for p, i in zip(parts, call.inputs,
                                                                  strict=True)]


def _evaluate(lifted: _Lifted, x: ca.MX) -> tuple[ca.MX, list[list[ca.MX]]]:
    """At x: the calls' outputs y(x) and each call's inputs as matrices."""
    u = ca.Function("inputs", [lifted.x], [lifted.u])(x)
    per_call, pos, ys = [], 0, []
    for call in lifted.calls:
        n = sum(i.numel() for i in call.inputs)
        vals = _split_inputs(call, u[pos:pos + n])
        pos += n
        per_call.append(vals)
        ys.extend(ca.vec(o.nz[:]) for o in call.function.call(vals))
    return ca.vertcat(*ys), per_call


def _slices(calls: list[_Call], size) -> list[slice]:  # noqa: ANN001 - size of a call
    out, pos = [], 0
    for c in calls:
        n = size(c)
        out.append(slice(pos, pos + n))
        pos += n
    return out


def derivative_functions(x: ca.MX, f: ca.MX, g: ca.MX, jacobian: bool = True,
                         hessian: bool = True, compiled: CompilePolicy = "never",
                         report: Callable[[str], None] | None = None,
                         gauss_newton: ca.MX | None = None,
                         regularization: float = 0.0,
                         ) -> tuple[ca.Function | None, ca.Function | None]:
    """(``jac_g``, ``hess_lag``) of the NLP (x, f, g) assembled from per-point blocks
    (module docstring), as IPOPT takes them: ``jac_g(x, p) -> (g, jac_g_x)`` and
    ``hess_lag(x, p, lam_f, lam_g) -> triu(H)``; either is None when not asked for, when
    there is no mapped call to lift or (the Hessian) when the calls' inputs are not linear
    in x. One lift of the graph serves both.

    ``compiled``: when the per-point derivatives run as compiled C (module docstring; where
    the compiler fails, they stay SX). ``report``: told, before it starts, of each
    compilation (not of a library found in the cache). ``gauss_newton``: a term of f whose
    curvature through the mapped calls the Hessian leaves out (its gradient is taken out
    of the calls' weights mu_c, its curvature in y kept): for a sum of squares of the
    calls' outputs, the Gauss-Newton model of it, exact where it does not depend on them.
    ``regularization``: epsilon >= 0 of a Levenberg-Marquardt term epsilon I added to the
    Hessian (the step's model only: the gradient and so the KKT points are unchanged)."""
    if regularization < 0 or not np.isfinite(regularization):
        raise ValueError(f"regularization must be a finite number >= 0, got {regularization}")
    exprs = [f, g] if gauss_newton is None else [f, g, gauss_newton]
    lifted = _lift(x, exprs) if (jacobian or hessian) else None
    if lifted is None:
        return None, None
    nx = x.shape[0]
    du_dx = ca.jacobian(lifted.u, x)
    linear_u = not ca.depends_on(du_dx, x)
    hessian = hessian and linear_u
    distinct = {(kind, hash(pp.base)): pp for kind, pp in _per_points(lifted.calls, hessian)}
    use_c = compile_decision(sum(pp.function.n_instructions() for pp in distinct.values()),
                             compiled)
    xs = ca.MX.sym("x", nx)
    y, per_call = _evaluate(lifted, xs)
    du_dx_of = ca.Function("du_dx", [x], [du_dx])
    # inputs linear in x (as the Hessian needs) make du/dx a constant: no call for it
    U = ca.MX(du_dx_of(np.zeros(nx))) if linear_u else du_dx_of(xs)
    y_of = _slices(lifted.calls, lambda c: sum(o.nnz() for o in c.outputs))
    u_of = _slices(lifted.calls, lambda c: sum(i.numel() for i in c.inputs))
    D = [_jacobian_blocks(c, v, use_c, report)
         for c, v in zip(lifted.calls, per_call, strict=True)]
    jac = hess = None
    if jacobian:
        g_lifted = lifted.exprs[1]
        # the calls g uses (f may have calls of its own)
        used = set(ca.jacobian_sparsity(g_lifted, lifted.y).get_col())
        in_g = [k for k, sl in enumerate(y_of) if used & set(range(sl.start, sl.stop))]
        light = ca.Function("light", [x, lifted.y], [g_lifted, ca.jacobian(g_lifted, x),
                                                     ca.jacobian(g_lifted, lifted.y)])
        g_value, gx, gy = light(xs, y)
        if in_g:
            y_rows = np.concatenate([np.arange(y_of[k].start, y_of[k].stop) for k in in_g])
            u_rows = np.concatenate([np.arange(u_of[k].start, u_of[k].stop) for k in in_g])
            DU = ca.mtimes(ca.diagcat(*[D[k] for k in in_g]), U[u_rows.tolist(), :])
            J = gx + ca.mtimes(gy[:, y_rows.tolist()], DU)
        else:
            J = gx
        jac = ca.Function("nlp_jac_g", [xs, ca.MX.sym("p", 0)], [g_value, J], ["x", "p"],
                          ["g", "jac_g_x"])
    if hessian:
        ny = lifted.y.shape[0]
        lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.shape[0])
        lagrangian = lam_f * lifted.exprs[0] + ca.dot(lam_g, lifted.exprs[1])
        z = ca.MX.sym("z", nx + ny)
        lag_z = ca.substitute([lagrangian], [x, lifted.y], [z[:nx], z[nx:]])[0]
        H_zz, grad_z = ca.hessian(lag_z, z)
        mu_z = grad_z[nx:]
        if gauss_newton is not None:
            gn_z = ca.substitute([lam_f * lifted.exprs[2]], [x, lifted.y], [z[:nx], z[nx:]])[0]
            mu_z = mu_z - ca.gradient(gn_z, z)[nx:]
        light = ca.Function("light_lagrangian", [z, lam_f, lam_g], [H_zz, mu_z])
        Hzz, mu = light(ca.vertcat(xs, y), lam_f, lam_g)
        Z = ca.vertcat(ca.MX(ca.DM.eye(nx)), ca.mtimes(ca.diagcat(*D), U))  # [I; dy/dx]
        B = ca.diagcat(*[_hessian_blocks(call, vals, mu[sl], use_c, report)
                         for call, vals, sl in zip(lifted.calls, per_call, y_of, strict=True)])
        H = ca.mtimes(Z.T, ca.mtimes(Hzz, Z)) + ca.mtimes(U.T, ca.mtimes(B, U))
        if regularization > 0:
            H = H + regularization * ca.MX(ca.DM.eye(nx))
        hess = ca.Function("hess_lag", [xs, ca.MX.sym("p", 0), lam_f, lam_g], [ca.triu(H)],
                           ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])
    return jac, hess


def jacobian_function(x: ca.MX, g: ca.MX) -> ca.Function | None:
    """``jac_g(x, p) -> (g, jac_g_x)`` assembled from the per-point Jacobians of g's mapped
    calls (module docstring), as IPOPT's ``jac_g``; None when g has no call to lift."""
    return derivative_functions(x, ca.MX(0), g, hessian=False)[0]


def hessian_function(x: ca.MX, f: ca.MX, g: ca.MX) -> ca.Function | None:
    """``hess_lag(x, p, lam_f, lam_g) -> triu(H)`` assembled from the per-point Hessians of
    the mapped calls of f and g (module docstring), as IPOPT's ``hess_lag``; None when there
    is no call to lift or the calls' inputs are not linear in x."""
    return derivative_functions(x, f, g, jacobian=False)[1]
