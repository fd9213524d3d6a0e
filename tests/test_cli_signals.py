"""SIGINT/SIGTERM: a running solve stops at the next IPOPT iteration and keeps its last
iterate (exit 130/143, one line); before the solve nothing is written."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys

import pytest

from predyn.cli import main
from predyn.cli.signals import Terminated
from tests.conftest import CONFIGS, MODELS

#: The sagittal walk with L-BFGS and a tolerance it does not reach: hundreds of iterations of
#: ~30 ms, so a signal surely arrives mid-solve.
LONG_SOLVE = ("solver: {hessian: limited-memory, tolerance: 1.0e-12, max_iterations: 100000, "
              "progress_every: 1, restarts: 0, ipopt: {acceptable_iter: 0}}")


@pytest.fixture
def long_walk(tmp_path):
    text = (CONFIGS / "walk_sagittal.yaml").read_text()
    text = text.replace("../models/", f"{MODELS}/")
    text = re.sub(r"^solver: .*$", LONG_SOLVE, text, flags=re.M)
    path = tmp_path / "long.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_mid_solve_keeps_the_last_iterate(long_walk, tmp_path, signum):
    out = tmp_path / "D"
    out.mkdir()
    (out / "summary.json").write_text('{"converged": true}')  # an earlier run's result
    # (a runner started in the background without job control ignores SIGINT, and the child
    # would inherit that: predyn keeps an ignored signal ignored; the test wants it heard)
    proc = subprocess.Popen([sys.executable, "-m", "predyn", "predict", str(long_walk), "--out",
                             str(out), "--no-html"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signum, signal.SIG_DFL))
    try:
        for line in proc.stdout:
            fields = line.split()
            if len(fields) >= 4 and fields[0].isdigit() and int(fields[0]) >= 3:
                proc.send_signal(signum)
                break
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signum, stderr
    assert len(stderr.strip().splitlines()) == 1, stderr
    assert f"{signal.Signals(signum).name}: stopped; last iterate kept in {out}" in stderr
    assert "NOT converged (interrupted)" in stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is False and summary["status"] == "interrupted"
    assert 3 <= summary["iterations"] < 100
    assert "run" in summary and (out / "cycle" / "solution.npz").is_file()


@pytest.mark.parametrize("raised,code", [(KeyboardInterrupt, 130), (Terminated, 143)])
def test_signal_before_the_solve_writes_nothing(tmp_path, capsys, monkeypatch, raised, code):
    def interrupted(path):
        raise raised()

    # The reader's own module global: no other module holds a reference to bind early.
    monkeypatch.setattr("predyn.config.loader.read_yaml", interrupted)
    out = tmp_path / "D"
    assert main(["predict", str(CONFIGS / "pendulum" / "case1.yaml"), "--out", str(out)]) == code
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "stopped; the output folder was left as it was" in err
    assert not out.exists()
