"""predyn.transcription.point_blocks: derivatives assembled from per-point blocks equal
CasADi's own."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.transcription import point_blocks

M = 7  # points


def _per_point_functions() -> tuple[ca.Function, ca.Function]:
    """Two per-point SX functions: one with a sparse output and two outputs, one whose
    output is a matrix (like frame positions)."""
    q, f = ca.SX.sym("q", 3), ca.SX.sym("f", 2)
    sparse = ca.SX(3, 1)
    sparse[0] = ca.sin(q[0]) * f[0] + q[1] * q[2]
    sparse[2] = ca.cos(q[2]) * f[1] ** 2
    two = ca.Function("two", [q, f], [sparse, ca.exp(0.3 * q[1]) * f[0]])
    frames = ca.Function("frames", [q], [ca.horzcat(ca.sin(q), q[0] * ca.cos(q) ** 2)])
    return two, frames


def _nlp(nested: bool = False, squared_input: bool = False) -> tuple[ca.MX, ca.MX, ca.MX]:
    """x, f and g of a small NLP built like a transcription's: mapped calls on scaled
    selections of x, then light nonlinear rows and a cost on the calls' outputs."""
    two, frames = _per_point_functions()
    x = ca.MX.sym("x", 5 * M + 1)
    scale = ca.DM(np.linspace(0.5, 2.0, 3))
    Q = ca.reshape(x[:3 * M], 3, M) * ca.repmat(scale, 1, M)
    F = ca.reshape(x[3 * M:5 * M], 2, M)
    if squared_input:
        F = F ** 2
    s, e = two.map(M)(Q, F)
    P = frames.map(M)(s if nested else Q)  # (3, 2 M)
    T = x[-1]
    g = ca.vertcat(ca.vec(s) - ca.vec(Q) * T, ca.vec(e) * ca.sum1(F).T,
                   ca.vec(P[:, ::2] - P[:, 1::2]), ca.sumsqr(x[:4]) - T ** 2)
    f = ca.sumsqr(e) * T + ca.sum1(ca.vec(P) ** 3) + ca.sumsqr(F)
    return x, f, g


def _point(n: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=n)


def test_jacobian_equals_casadi_with_its_sparsity() -> None:
    x, _, g = _nlp()
    jac = point_blocks.jacobian_function(x, g)
    ref = ca.Function("ref", [x], [g, ca.jacobian(g, x)])
    x0 = _point(x.shape[0])
    g_ref, J_ref = ref(x0)
    g_new, J_new = jac(x0, np.zeros(0))
    assert np.allclose(g_new.full(), g_ref.full(), rtol=0, atol=1e-13)
    assert J_new.sparsity() == J_ref.sparsity()
    assert np.max(np.abs((J_new - J_ref).full())) <= 1e-12 * np.max(np.abs(J_ref.full()))


def test_hessian_equals_casadi() -> None:
    x, f, g = _nlp()
    hess = point_blocks.hessian_function(x, f, g)
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", g.shape[0])
    ref = ca.Function("ref", [x, lf, lg],
                      [ca.triu(ca.hessian(lf * f + ca.dot(lg, g), x)[0])])
    x0, lam = _point(x.shape[0]), _point(g.shape[0], seed=2)
    A = ref(x0, 0.7, lam).full()
    B = hess(x0, np.zeros(0), 0.7, lam).full()
    assert np.max(np.abs(A)) > 1.0  # the test point has curvature to compare
    assert np.max(np.abs(A - B)) <= 1e-12 * np.max(np.abs(A))
    assert np.allclose(B, np.triu(B))


def test_calls_fed_by_calls_fall_back_to_casadi() -> None:
    x, f, g = _nlp(nested=True)
    assert point_blocks.jacobian_function(x, g) is None
    assert point_blocks.hessian_function(x, f, g) is None


def test_hessian_needs_inputs_linear_in_x() -> None:
    """With u(x) nonlinear the formula would miss (dLambda/du) d2u/dx2: no Hessian, but the
    Jacobian (chain rule only) still holds."""
    x, f, g = _nlp(squared_input=True)
    assert point_blocks.hessian_function(x, f, g) is None
    jac = point_blocks.jacobian_function(x, g)
    x0 = _point(x.shape[0])
    J_ref = ca.Function("ref", [x], [ca.jacobian(g, x)])(x0).full()
    assert np.max(np.abs(jac(x0, np.zeros(0))[1].full() - J_ref)) <= 1e-12 * np.max(
        np.abs(J_ref))


def test_no_mapped_call_no_function() -> None:
    x = ca.MX.sym("x", 3)
    g = ca.vertcat(ca.sin(x[0]) * x[1], x[2] ** 2)
    assert point_blocks.jacobian_function(x, g) is None
    assert point_blocks.hessian_function(x, ca.sumsqr(x), g) is None


def test_per_point_derivatives_are_built_once_per_function() -> None:
    """Two NLPs over the same per-point functions (a mesh refinement, a sweep's points)
    share the per-point Jacobians and Hessians; both NLPs' derivatives stay right."""
    two, frames = _per_point_functions()
    for points in (3, 5):
        x = ca.MX.sym("x", 5 * points)
        Q = ca.reshape(x[:3 * points], 3, points)
        F = ca.reshape(x[3 * points:], 2, points)
        s, e = two.map(points)(Q, F)
        g = ca.vertcat(ca.vec(s), ca.vec(e) ** 2, ca.vec(frames.map(points)(Q)))
        jac = point_blocks.jacobian_function(x, g)
        hess = point_blocks.hessian_function(x, ca.sumsqr(e), g)
        x0 = _point(x.shape[0])
        J_ref = ca.Function("ref", [x], [ca.jacobian(g, x)])(x0).full()
        assert np.max(np.abs(jac(x0, np.zeros(0))[1].full() - J_ref)) <= 1e-12 * np.max(
            np.abs(J_ref))
        assert hess is not None
    built = [k for k, v in point_blocks._BUILT.items() if v.base.name() in ("two", "frames")
             and hash(v.base) in (hash(two), hash(frames))]
    assert sorted(kind for kind, _ in built) == ["hessian", "hessian", "jacobian", "jacobian"]


def test_compiled_per_point_derivatives_equal_casadi(tmp_path, monkeypatch) -> None:
    """compiled="always": the per-point Jacobians and Hessians run as C libraries built into
    the cache (each compilation announced first), and both matrices stay CasADi's."""
    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path))
    x, f, g = _nlp()
    told: list[str] = []
    jac, hess = point_blocks.derivative_functions(x, f, g, compiled="always",
                                                  report=told.append)
    libraries = sorted(p.name for p in tmp_path.glob("*.so"))
    assert [n.split("_")[0] for n in libraries] == ["hess", "hess", "jac", "jac"]
    assert len(told) == 4 and all(t.startswith("[compile] ") for t in told)
    assert point_blocks.uses_compiled(jac) and point_blocks.uses_compiled(hess)
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", g.shape[0])
    ref = ca.Function("ref", [x, lf, lg], [ca.jacobian(g, x),
                                           ca.triu(ca.hessian(lf * f + ca.dot(lg, g), x)[0])])
    x0, lam = _point(x.shape[0]), _point(g.shape[0], seed=2)
    J_ref, H_ref = (m.full() for m in ref(x0, 0.7, lam))
    assert np.max(np.abs(jac(x0, np.zeros(0))[1].full() - J_ref)) <= 1e-12 * np.max(
        np.abs(J_ref))
    assert np.max(np.abs(hess(x0, np.zeros(0), 0.7, lam).full() - H_ref)) <= 1e-12 * np.max(
        np.abs(H_ref))


def test_a_failing_compiler_leaves_the_sx_functions(monkeypatch) -> None:
    def no_compiler(*args, **kwargs):
        raise point_blocks.CompilationError("no C compiler found")

    monkeypatch.setattr(point_blocks, "compile_function", no_compiler)
    monkeypatch.setattr(point_blocks, "_FAILURES_TOLD", set())
    x, f, g = _nlp()
    told: list[str] = []
    jac, hess = point_blocks.derivative_functions(x, f, g, compiled="always",
                                                  report=told.append)
    assert not point_blocks.uses_compiled(jac, hess)
    assert len(told) == 1 and "not compiled (no C compiler found)" in told[0]  # once
    x0 = _point(x.shape[0])
    J_ref = ca.Function("ref", [x], [ca.jacobian(g, x)])(x0).full()
    assert np.max(np.abs(jac(x0, np.zeros(0))[1].full() - J_ref)) <= 1e-12 * np.max(
        np.abs(J_ref))


def test_compile_decision() -> None:
    limit = point_blocks.AUTO_COMPILE_MAX_INSTRUCTIONS
    assert point_blocks.compile_decision(limit, "auto") is True
    assert point_blocks.compile_decision(limit + 1, "auto") is None  # what the cache has
    assert point_blocks.compile_decision(10 * limit, "always") is True
    assert point_blocks.compile_decision(1, "never") is False
    with pytest.raises(ValueError, match="compiled: expected one of"):
        point_blocks.compile_decision(1, "sometimes")


def test_auto_above_its_limit_uses_only_the_libraries_the_cache_has(tmp_path,
                                                                    monkeypatch) -> None:
    """Too large to compile on the way ("auto" above AUTO_COMPILE_MAX_INSTRUCTIONS): SX until
    one run with "always" has filled the cache, the libraries from then on (in a new process
    too), and no compilation announced for them; the SX case tells once how to compile them."""
    from predyn.built_once import BuiltOnce

    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(point_blocks, "AUTO_COMPILE_MAX_INSTRUCTIONS", 0)
    monkeypatch.setattr(point_blocks, "_FAILURES_TOLD", set())
    x, f, g = _nlp()
    told: list[str] = []
    assert not point_blocks.uses_compiled(*point_blocks.derivative_functions(
        x, f, g, compiled="auto", report=told.append))
    assert not list(tmp_path.glob("*.so"))
    # nothing compiled, and one line, once per process, on how to compile them once
    [hint] = told
    assert "not compiled on this machine" in hint and "predyn model compile" in hint
    told.clear()
    point_blocks.derivative_functions(x, f, g, compiled="auto", report=told.append)
    assert not told
    assert point_blocks.uses_compiled(*point_blocks.derivative_functions(
        x, f, g, compiled="always", report=told.append))
    assert len(told) == 4  # compiled now
    monkeypatch.setattr(point_blocks, "_LOADED", BuiltOnce(32))  # as a new process
    told.clear()
    jac, hess = point_blocks.derivative_functions(x, f, g, compiled="auto", report=told.append)
    assert point_blocks.uses_compiled(jac, hess) and not told
    x0 = _point(x.shape[0])
    J_ref = ca.Function("ref", [x], [ca.jacobian(g, x)])(x0).full()
    assert np.max(np.abs(jac(x0, np.zeros(0))[1].full() - J_ref)) <= 1e-12 * np.max(
        np.abs(J_ref))


def test_gauss_newton_term_drops_only_its_curvature_through_the_calls() -> None:
    """With ``gauss_newton`` a sum of squares r(y)'r(y) of the calls' outputs, the Hessian
    is the exact one less that term's 2 sum_k r_k d2 r_k / dx2 (2 J_r' J_r left of it); a
    term that does not pass through the calls is left exact."""
    x, f, g = _nlp()
    two, _ = _per_point_functions()
    Q = ca.reshape(x[:3 * M], 3, M) * ca.repmat(ca.DM(np.linspace(0.5, 2.0, 3)), 1, M)
    F = ca.reshape(x[3 * M:5 * M], 2, M)
    _, e = two.map(M)(Q, F)
    r = ca.vec(e)[1:] - ca.vec(e)[:-1]  # differences of a call's output, as the smoothing
    sq = ca.sumsqr(r)
    x0, lam_g = _point(x.shape[0]), _point(g.shape[0], 2)
    total = f + sq

    def hessian(gauss_newton: ca.MX | None) -> np.ndarray:
        _, hess = point_blocks.derivative_functions(x, total, g, gauss_newton=gauss_newton)
        return ca.densify(hess(x0, np.zeros(0), 1.0, lam_g)).full()

    exact = ca.Function("h", [x], [ca.triu(ca.hessian(total + ca.dot(ca.DM(lam_g), g),
                                                      x)[0])])(x0).full()
    r_val = ca.Function("r", [x], [r])(x0).full().ravel()
    curvature = sum(r_val[k] * ca.Function("h", [x], [ca.hessian(r[k], x)[0]])(x0).full()
                    for k in range(r_val.size))
    gn_ref = np.triu(np.triu(exact) + np.triu(exact, 1).T - 2 * curvature)
    assert np.max(np.abs(hessian(None) - exact)) <= 1e-10 * np.max(np.abs(exact))
    got = hessian(sq)
    assert np.max(np.abs(got - gn_ref)) <= 1e-10 * np.max(np.abs(exact))
    assert np.max(np.abs(got - exact)) > 1e-3 * np.max(np.abs(exact))  # it did change
    # a sum of squares of the unknowns alone: its Gauss-Newton model is itself
    plain = ca.sumsqr(x[3 * M:5 * M])
    _, hess = point_blocks.derivative_functions(x, total, g, gauss_newton=plain)
    assert np.allclose(ca.densify(hess(x0, np.zeros(0), 1.0, lam_g)).full(), exact,
                       rtol=0, atol=1e-10 * np.max(np.abs(exact)))


def test_regularization_adds_epsilon_to_the_diagonal_only() -> None:
    """``regularization`` epsilon: the Hessian plus epsilon I (a Levenberg-Marquardt term of
    the step's model), the Jacobian unchanged; a negative epsilon is an error."""
    x, f, g = _nlp()
    x0, lam = _point(x.shape[0]), _point(g.shape[0], seed=2)
    jac0, hess0 = point_blocks.derivative_functions(x, f, g)
    jac1, hess1 = point_blocks.derivative_functions(x, f, g, regularization=1e-3)
    H0 = ca.densify(hess0(x0, np.zeros(0), 0.7, lam)).full()
    H1 = ca.densify(hess1(x0, np.zeros(0), 0.7, lam)).full()
    assert np.allclose(H1 - H0, 1e-3 * np.eye(x.shape[0]), rtol=0, atol=1e-12)
    assert np.array_equal(jac1(x0, np.zeros(0))[1].full(), jac0(x0, np.zeros(0))[1].full())
    with pytest.raises(ValueError, match="regularization"):
        point_blocks.derivative_functions(x, f, g, regularization=-1.0)


def test_a_per_point_function_of_one_row_equals_casadi() -> None:
    """A per-point function with one output row (a single clearance row per point): its
    mapped output is a row vector, whose blocks are placed like a column's."""
    q = ca.SX.sym("q", 3)
    one = ca.Function("one", [q], [ca.sumsqr(q) * ca.sin(q[0])])
    x = ca.MX.sym("x", 3 * M)
    g = ca.vec(one.map(M)(ca.reshape(x, 3, M))) + 0.1 * x[:M] ** 2
    jac = point_blocks.jacobian_function(x, g)
    ref = ca.Function("ref", [x], [ca.jacobian(g, x)])
    x0 = _point(x.shape[0])
    J_new = jac(x0, np.zeros(0))[1]
    J_ref = ref(x0)
    assert np.max(np.abs((J_new - J_ref).full())) <= 1e-12 * np.max(np.abs(J_ref.full()))
    f = ca.sumsqr(x)
    hess = point_blocks.hessian_function(x, f, g)
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", g.shape[0])
    href = ca.Function("href", [x, lf, lg], [ca.triu(ca.hessian(lf * f + ca.dot(lg, g), x)[0])])
    lam = _point(g.shape[0], seed=2)
    A, B = href(x0, 0.7, lam).full(), hess(x0, np.zeros(0), 0.7, lam).full()
    assert np.max(np.abs(A - B)) <= 1e-12 * np.max(np.abs(A))
