"""scripts/bench_nlp_functions.py: the NLP's Jacobian timed as IPOPT gets it: CasADi's MX
and SX, and assembled from per-point blocks (SX and compiled)."""

from __future__ import annotations

import json

import pytest

from tests.conftest import SMALL_WALK_SOLVER, load_script, sagittal_walk_data, write_config


def _bench():  # noqa: ANN202 - the script as a module
    return load_script("bench_nlp_functions")


def test_both_variants_time_the_same_jacobian_of_the_walk_s_first_nlp(tmp_path, capsys):
    # (12 intervals: on a smaller NLP CasADi's Jacobian calls no mapped function in forward
    # mode, and the sweep below would have nothing to show)
    config = write_config(tmp_path, sagittal_walk_data(12, solver=SMALL_WALK_SOLVER))
    assert _bench().main([str(config), "--repeat", "1", "--per-point"]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["n_variables"] > 0 and out["n_constraints"] > 0
    assert set(out["variants"]) == {"mx", "sx", "blocks", "blocks-c"}
    # each per-point derivative, in the SX machine and compiled: the same outputs
    names = {r["function"] for r in out["per_point"]}
    assert {"jac_inverse_dynamics", "hess_inverse_dynamics"} <= names
    for r in out["per_point"]:
        assert r["compiled"] and r["sx_s"] > 0 and r["c_s"] > 0 and r["max_abs_diff"] < 1e-9
    for row in out["variants"].values():
        assert row["setup_s"] > 0 and row["jac_g_s"] > 0 and row["hess_l_s"] > 0
        # the expanded NLP's and the assembled Jacobians and Hessians are the same
        # matrices, not just faster
        assert row["jac_g_max_abs_diff_vs_mx"] < 1e-8
        assert row["hess_l_max_abs_diff_vs_mx"] < 1e-6
    # the ratios are of the timed calls, against MX's
    mx = out["variants"]["mx"]["jac_g_s"]
    for name, row in out["variants"].items():
        assert out["ratios_vs_mx"][name]["jac_g"] == pytest.approx(row["jac_g_s"] / mx)
    # the MX Jacobian's sweep: mapped per-point functions, each in some forward directions
    sweep = out["mx_jacobian"]
    assert sweep["operations"] > 0 and sweep["forward_directions"]
    assert all(d >= 1 for d in sweep["forward_directions"].values())


def test_the_compiled_jacobian_is_the_same_matrix(tmp_path, capsys):
    config = write_config(tmp_path, sagittal_walk_data(4, solver=SMALL_WALK_SOLVER))
    assert _bench().main([str(config), "--repeat", "1", "--compile"]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    row = out["variants"]["compiled"]
    assert row["jac_g_s"] > 0 and row["hess_l_s"] is None  # (only the Jacobian is compiled)
    assert row["jac_g_max_abs_diff_vs_mx"] < 1e-8
