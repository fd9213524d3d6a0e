"""compile_function: generated C equals the SX function, Jacobian included; cached by hash."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from predyn.dynamics import codegen, compile_function, inverse_dynamics


@pytest.fixture(scope="module")
def model() -> pin.Model:
    return pin.buildSampleModelManipulator()  # 6 revolute DOF: compiles in well under 1 s


@pytest.fixture(scope="module")
def tau_fn(model) -> ca.Function:
    return inverse_dynamics(model, backend="predyn")


@pytest.fixture(scope="module")
def compiled(tau_fn, tmp_path_factory):
    cache = tmp_path_factory.mktemp("predyn_cache")
    return compile_function(tau_fn, cache_dir=cache), cache


def _states(model, n=20, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (pin.integrate(model, pin.neutral(model), rng.normal(size=model.nv)),
               rng.normal(size=model.nv), rng.normal(size=model.nv))


def test_compiled_equals_sx(model, tau_fn, compiled):
    ext, _ = compiled
    assert ext.is_a("External")
    assert ext.name_in() == tau_fn.name_in() and ext.name_out() == tau_fn.name_out()
    data = model.createData()
    for q, v, a in _states(model):
        tau = np.array(ext(q, v, a)).ravel()
        np.testing.assert_allclose(tau, np.array(tau_fn(q, v, a)).ravel(), atol=1e-12)
        np.testing.assert_allclose(tau, pin.rnea(model, data, q, v, a), atol=1e-9)


def test_external_jacobian_equals_sx_jacobian(model, tau_fn, compiled):
    ext, _ = compiled
    J_ext, J_sx = ext.jacobian(), tau_fn.jacobian()
    assert J_ext.is_a("External") and J_ext.name() == f"jac_{tau_fn.name()}"
    data = model.createData()
    for q, v, a in _states(model, seed=1):
        for x, y in zip(J_ext(q, v, a, 0), J_sx(q, v, a, 0), strict=True):
            np.testing.assert_allclose(np.array(ca.densify(x)), np.array(ca.densify(y)),
                                       atol=1e-12)
        dq, dv, da = pin.computeRNEADerivatives(model, data, q, v, a)
        np.testing.assert_allclose(np.array(ca.densify(J_ext(q, v, a, 0)[0])), dq, atol=1e-9)
    # MX graphs differentiate through the compiled Jacobian.
    Q = ca.MX.sym("q", model.nq)
    q, v, a = next(_states(model, n=1, seed=2))
    g = ca.Function("g", [Q], [ca.gradient(ca.sumsqr(ext(Q, v, a)), Q)])
    tau = pin.rnea(model, data, q, v, a)
    dq = pin.computeRNEADerivatives(model, data, q, v, a)[0]
    np.testing.assert_allclose(np.array(g(q)).ravel(), 2 * dq.T @ tau, rtol=1e-9, atol=1e-9)


def test_second_call_compiles_nothing(tau_fn, compiled, monkeypatch):
    ext, cache = compiled
    libraries = sorted(cache.glob("*.so"))
    assert len(libraries) == 1 and libraries[0].name.startswith("inverse_dynamics_")
    assert not [p for p in cache.iterdir() if p.name.startswith(".")]  # no temporaries left

    def fail(*args, **kwargs):
        raise AssertionError("compiled again")

    monkeypatch.setattr(codegen, "_build", fail)
    again = compile_function(tau_fn, cache_dir=cache)
    q = np.zeros(tau_fn.size1_in(0))
    np.testing.assert_allclose(np.array(again(q, q, q)), np.array(ext(q, q, q)))


def test_cache_key_follows_source_and_flags(tau_fn, tmp_path, monkeypatch):
    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path))
    assert codegen.default_cache_dir() == tmp_path
    x = ca.SX.sym("x", 2)
    small = ca.Function("small", [x], [ca.sin(x) * x[0]], ["x"], ["y"])
    compile_function(small)  # default cache dir from the environment
    compile_function(small, opt_level="-O0")
    other = ca.Function("small", [x], [ca.cos(x) * x[0]], ["x"], ["y"])
    compile_function(other)
    assert len(list(tmp_path.glob("small_*.so"))) == 3


def test_derivative_orders(tmp_path):
    x = ca.SX.sym("x", 2)
    f = ca.Function("poly", [x], [ca.vertcat(x[0] ** 3 * x[1], x[1] ** 2)], ["x"], ["y"])
    plain = compile_function(f, cache_dir=tmp_path, derivative_order=0)
    second = compile_function(f, cache_dir=tmp_path, derivative_order=2)
    x0 = np.array([0.7, -1.3])
    H_ext = second.jacobian().jacobian()
    assert H_ext.is_a("External")
    H_sx = f.jacobian().jacobian()
    for u, w in zip(H_ext(x0, 0, 0), H_sx(x0, 0, 0), strict=True):
        np.testing.assert_allclose(np.array(ca.densify(u)), np.array(ca.densify(w)))
    np.testing.assert_allclose(np.array(plain(x0)), np.array(f(x0)))
    with pytest.raises(ValueError, match="derivative_order"):
        compile_function(f, cache_dir=tmp_path, derivative_order=3)


def test_an_nlp_is_not_compiled(tmp_path):
    x = ca.MX.sym("x", 2)
    solver = ca.nlpsol("solver", "ipopt", {"x": x, "f": ca.sumsqr(x)})
    with pytest.raises(codegen.CompilationError, match="not the NLP"):
        compile_function(solver, cache_dir=tmp_path)


def test_on_build_is_told_of_a_compilation_only(tau_fn, tmp_path):
    built: list = []
    compile_function(tau_fn, cache_dir=tmp_path, derivative_order=0, on_build=built.append)
    compile_function(tau_fn, cache_dir=tmp_path, derivative_order=0, on_build=built.append)
    assert len(built) == 1 and built[0].parent == tmp_path and built[0].suffix == ".so"


def test_a_key_names_the_library_and_spares_the_code_generation(tau_fn, tmp_path, monkeypatch):
    first = compile_function(tau_fn, cache_dir=tmp_path, derivative_order=0, key="v1")
    assert len(list(tmp_path.glob("*.so"))) == 1

    def fail(*args, **kwargs):
        raise AssertionError("generated the C again")

    monkeypatch.setattr(codegen, "generate_source", fail)
    again = compile_function(tau_fn, cache_dir=tmp_path, derivative_order=0, key="v1")
    q = np.full(tau_fn.size1_in(0), 0.3)
    np.testing.assert_allclose(np.array(again(q, q, q)), np.array(first(q, q, q)))
    monkeypatch.undo()
    compile_function(tau_fn, cache_dir=tmp_path, derivative_order=0, key="v2")
    assert len(list(tmp_path.glob("*.so"))) == 2  # another key, another library
