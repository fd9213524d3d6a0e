"""Benchmark predyn's symbolic inverse dynamics against Pinocchio's C++ (single thread).

For models/human55.urdf (fixed base, 55 DOF; talos stands in when it is missing) and
example-robot-data's talos_reduced with a free-flyer: the time to build the SX graph, the time
per call of tau and of its Jacobian w.r.t. (q, v, a) -- by CasADi's virtual machine and as
compiled C (``compile_function``, gcc -O1) -- and of ``pin.rnea`` and
``pin.computeRNEADerivatives``. Prints a table and, last, one JSON line of the figures.

Usage: python scripts/bench_dynamics.py [--n 1000] [--repeats 7]
"""

from __future__ import annotations

import os

os.environ["OMP_NUM_THREADS"] = "1"  # before numpy/casadi load their thread pools

import argparse  # noqa: E402
import json  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

from predyn.dynamics import compile_function, inverse_dynamics  # noqa: E402
from predyn.dynamics.reference_models import load_example_robot  # noqa: E402

HUMAN55 = Path(__file__).resolve().parents[1] / "models" / "human55.urdf"
TALOS = "talos_data/robots/talos_reduced.urdf"


def best_of(repeats: int, run) -> float:
    """Smallest wall time of ``repeats`` runs (s): the machine is shared, noise only adds."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
    return min(times)


def per_call_batched(fn: ca.Function, args: list[ca.DM], n: int, repeats: int) -> float:
    """us per call, from ``fn.map(n, "serial")`` over n states in one call (no Python loop)."""
    batched = fn.map(n, "serial")
    batched(*args)  # warm-up: allocations, first-touch of the code
    return best_of(repeats, lambda: batched(*args)) / n * 1e6


def per_call_pinocchio(fun, states, repeats: int) -> float:
    """us per call of a Pinocchio binding in a Python loop, minus the empty loop."""
    def loop():
        for q, v, a in states:
            fun(q, v, a)

    def empty():
        for _q, _v, _a in states:  # same unpacking, no call
            pass

    return (best_of(repeats, loop) - best_of(repeats, empty)) / len(states) * 1e6


def binding_floor_us(n: int, repeats: int) -> tuple[float, float]:
    """us per call of pin.rnea and computeRNEADerivatives on a 1-DOF model in the same loop.

    The C++ work for one revolute joint is a few dozen ns, so this is (an upper bound of)
    what the Python binding itself costs per call; subtracting it from a model's Pinocchio time
    estimates Pinocchio's bare C++ time, which is the fair reference for our batched calls.
    """
    one = pin.Model()
    jid = one.addJoint(0, pin.JointModelRY(), pin.SE3.Identity(), "j")
    one.appendBodyToJoint(jid, pin.Inertia.Random(), pin.SE3.Identity())
    data = one.createData()
    states = [(np.array([x]), np.array([x]), np.array([x]))
              for x in np.linspace(-1, 1, n)]
    return (per_call_pinocchio(lambda q, v, a: pin.rnea(one, data, q, v, a), states, repeats),
            per_call_pinocchio(lambda q, v, a: pin.computeRNEADerivatives(one, data, q, v, a),
                               states, repeats))


def bench_model(label: str, model: pin.Model, n: int, repeats: int) -> dict:
    rng = np.random.default_rng(0)
    states = [(pin.integrate(model, pin.neutral(model), rng.normal(size=model.nv)),
               rng.normal(size=model.nv), rng.normal(size=model.nv)) for _ in range(n)]
    Q, V, A = (ca.DM(np.column_stack([s[k] for s in states])) for k in range(3))
    no_tau = ca.DM(model.nv, n)  # the Jacobian's nominal-output input (empty sparsity)

    t0 = time.perf_counter()
    f_tau_only = inverse_dynamics(model, jacobian="ad", backend="predyn")
    graph_tau_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    f = inverse_dynamics(model, backend="predyn")
    graph_s = time.perf_counter() - t0
    J = f.jacobian()
    J_ad = f_tau_only.jacobian()

    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        f_c = compile_function(f, cache_dir=cache, opt_level="-O1")
        compile_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        f_c = compile_function(f, cache_dir=cache, opt_level="-O1")
        compile_cached_s = time.perf_counter() - t0
        J_c = f_c.jacobian()

        r = {
            "model": label, "nq": model.nq, "nv": model.nv,
            "graph_build_s": graph_s, "graph_build_tau_only_s": graph_tau_s,
            "tau_instructions": f.n_instructions(), "jacobian_instructions": J.n_instructions(),
            "jacobian_ad_instructions": J_ad.n_instructions(),
            "compile_s": compile_s, "compile_s_cached": compile_cached_s,
            "tau_vm_us": per_call_batched(f, [Q, V, A], n, repeats),
            "tau_compiled_us": per_call_batched(f_c, [Q, V, A], n, repeats),
            "jacobian_vm_us": per_call_batched(J, [Q, V, A, no_tau], n, repeats),
            "jacobian_ad_vm_us": per_call_batched(J_ad, [Q, V, A, no_tau], n,
                                                  max(1, repeats // 3)),
            "jacobian_compiled_us": per_call_batched(J_c, [Q, V, A, no_tau], n, repeats),
        }
    data = model.createData()
    r["pin_rnea_us"] = per_call_pinocchio(lambda q, v, a: pin.rnea(model, data, q, v, a),
                                          states, repeats)
    r["pin_derivatives_us"] = per_call_pinocchio(
        lambda q, v, a: pin.computeRNEADerivatives(model, data, q, v, a), states, repeats)
    floor_rnea, floor_der = binding_floor_us(n, repeats)
    r["pin_binding_floor_us"] = floor_rnea
    r["pin_rnea_cpp_us"] = max(r["pin_rnea_us"] - floor_rnea, 1e-3)
    r["pin_derivatives_cpp_us"] = max(r["pin_derivatives_us"] - floor_der, 1e-3)
    r["rnea_ratio_vm"] = r["tau_vm_us"] / r["pin_rnea_cpp_us"]
    r["rnea_ratio_compiled"] = r["tau_compiled_us"] / r["pin_rnea_cpp_us"]
    r["jacobian_ratio_vm"] = r["jacobian_vm_us"] / r["pin_derivatives_cpp_us"]
    r["jacobian_ratio_compiled"] = r["jacobian_compiled_us"] / r["pin_derivatives_cpp_us"]
    r["rnea_ratio_compiled_python_loop"] = r["tau_compiled_us"] / r["pin_rnea_us"]
    r["jacobian_ratio_compiled_python_loop"] = (r["jacobian_compiled_us"]
                                                / r["pin_derivatives_us"])
    return r


def print_table(results: list[dict], n: int, repeats: int) -> None:
    print(f"\nus per call, best of {repeats} runs over N={n} random states "
          "(OMP_NUM_THREADS=1)")
    print("  ours: fn.map(N, 'serial') in one call / N (CasADi VM, or compiled gcc -O1);")
    print("  pinocchio: Python loop over the same N states minus an empty loop / N; 'C++'")
    print("  rows also subtract the binding's per-call cost (the same call on a 1-DOF model),")
    print("  and the ratios compare against those C++ estimates.")
    head = f"{'':38s}" + "".join(f"{r['model']:>22s}" for r in results)
    print(head)
    rows = [
        ("graph build, tau + analytic jac (s)", "graph_build_s", "{:.3f}"),
        ("graph build, tau only (s)", "graph_build_tau_only_s", "{:.3f}"),
        ("SX instructions tau", "tau_instructions", "{:d}"),
        ("SX instructions jac (analytic)", "jacobian_instructions", "{:d}"),
        ("SX instructions jac (CasADi AD)", "jacobian_ad_instructions", "{:d}"),
        ("compile, cold cache (s)", "compile_s", "{:.2f}"),
        ("compile, cached (s)", "compile_s_cached", "{:.3f}"),
        ("tau  ours, VM", "tau_vm_us", "{:.2f}"),
        ("tau  ours, compiled", "tau_compiled_us", "{:.2f}"),
        ("tau  pin.rnea (Python loop)", "pin_rnea_us", "{:.2f}"),
        ("tau  pin.rnea (C++ estimate)", "pin_rnea_cpp_us", "{:.2f}"),
        ("jac  ours analytic, VM", "jacobian_vm_us", "{:.2f}"),
        ("jac  ours CasADi AD, VM", "jacobian_ad_vm_us", "{:.2f}"),
        ("jac  ours analytic, compiled", "jacobian_compiled_us", "{:.2f}"),
        ("jac  pin.computeRNEADerivatives (loop)", "pin_derivatives_us", "{:.2f}"),
        ("jac  pin.computeRNEADerivatives (C++)", "pin_derivatives_cpp_us", "{:.2f}"),
        ("ratio tau compiled / pin (<= 1.0)", "rnea_ratio_compiled", "{:.2f}"),
        ("ratio jac compiled / pin (<= 1.5)", "jacobian_ratio_compiled", "{:.2f}"),
        ("ratio tau VM / pin", "rnea_ratio_vm", "{:.2f}"),
        ("ratio jac VM / pin", "jacobian_ratio_vm", "{:.2f}"),
    ]
    for label, key, fmt in rows:
        print(f"{label:38s}" + "".join(f"{fmt.format(r[key]):>22s}" for r in results))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000, help="states per batch")
    parser.add_argument("--repeats", type=int, default=7, help="runs per timing (best kept)")
    args = parser.parse_args()

    talos = load_example_robot(TALOS, free_flyer=True)
    if HUMAN55.is_file():
        primary = ("human55", pin.buildModelFromUrdf(str(HUMAN55)))
    else:
        print(f"{HUMAN55} is missing: talos_reduced stands in for human55")
        primary = ("talos (for human55)", talos)
    results = [bench_model(*primary, args.n, args.repeats),
               bench_model("talos_reduced+ff", talos, args.n, args.repeats)]
    print_table(results, args.n, args.repeats)
    main_r = results[0]
    summary = {k: main_r[k] for k in ("rnea_ratio_compiled", "jacobian_ratio_compiled",
                                       "graph_build_s", "compile_s", "compile_s_cached")}
    summary["model"] = main_r["model"]
    summary["targets"] = {"rnea_ratio_compiled": 1.0, "jacobian_ratio_compiled": 1.5,
                          "graph_build_s": 1.0, "compile_s": 20.0}
    summary["models"] = {r["model"]: {k: (round(v, 6) if isinstance(v, float) else v)
                                      for k, v in r.items()} for r in results}
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
