"""Normative data (predyn.validation.norms): the packaged file, a lab's CSV, and the proof that
the norms never enter a walk's NLP."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from predyn.errors import InputError
from predyn.validation import norms as N
from tests.conftest import ROOT


def test_packaged_data_has_sources_and_consistent_curves() -> None:
    norms = N.load_norms()
    assert N.NORMS_FILE.is_file() and N.NORMS_FILE.is_relative_to(ROOT / "predyn")
    assert norms.primary in norms.curve_sets
    for s in norms.curve_sets.values():
        assert len(s.source) > 40 and s.pct[0] == 0 and s.pct[-1] == 100
        for name, c in s.curves.items():
            assert c.mean.shape == s.pct.shape, (s.id, name)
            assert c.sd is None or (c.sd.shape == s.pct.shape and np.all(c.sd >= 0))
    for name, f in norms.features.items():
        assert f.source and (f.range is not None or (f.mean is not None and f.sd > 0)), name
    knee = norms.curve_sets["schwartz2008_free"].curves["knee_flexion"]
    assert knee.mean.max() == pytest.approx(59.1317)  # the reference's number, unchanged
    assert 10.0 <= norms.pelvis_offset_deg <= 12.0


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "lab.csv"
    path.write_text(text)
    return path


def test_user_csv_is_read(tmp_path) -> None:
    rows = "".join(f"{p},{5 + p / 10},3,{p / 100}\n" for p in range(0, 101, 10))
    path = _write(tmp_path, "percent,knee_flexion_mean,knee_flexion_sd,vgrf_bw_mean\n" + rows)
    s = N.read_curves_csv(path)
    assert set(s.curves) == {"knee_flexion", "vgrf_bw"}
    np.testing.assert_array_equal(s.pct, np.arange(0, 101, 10))
    assert s.curves["vgrf_bw"].sd is None and s.curves["knee_flexion"].unit == "deg"
    merged = N.with_user_curves(N.load_norms(), s, replace=True)
    assert "knee_flexion" not in merged.curve_sets["schwartz2008_free"].curves
    assert merged.feature_curve("knee_flexion")[0].id == s.id
    assert merged.feature_curve("hip_flexion")[0].id == "schwartz2008_free"


@pytest.mark.parametrize("text, key", [
    ("pct_x,knee_flexion_mean\n0,1\n50,2\n100,3\n", "header"),
    ("percent,knee_flexion_mean\n0,1\n50,abc\n100,3\n", "column knee_flexion_mean"),
    ("percent,knee_flexion_mean\n0,1\n50,\n100,3\n", "column knee_flexion_mean"),
    ("percent,kneeflexion_mean\n0,1\n50,2\n100,3\n", "column kneeflexion_mean"),
    ("percent,knee_flexion_sd\n0,1\n50,2\n100,3\n", "column knee_flexion_sd"),
    ("percent,knee_flexion_mean,knee_flexion_sd\n0,1,1\n50,2,-1\n100,3,1\n",
     "column knee_flexion_sd"),
    ("percent,knee_flexion_mean\n0,1\n60,2\n50,3\n", "column percent"),
    ("percent,knee_flexion_mean\n0,1\n", None),
    ("percent,knee_flexion_mean\n0,1\n50,2\n100,3\n", "column percent"),  # 50 % apart
])
def test_bad_user_csv_names_file_and_column(tmp_path, text: str, key: str | None) -> None:
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as err:
        N.read_curves_csv(path)
    msg = str(err.value)
    assert str(path) in msg and "\n" not in msg
    if key is not None:
        assert err.value.key == key and key in msg


#: Builds the shipped sagittal walk's NLP in a fresh interpreter and saves x0, the bounds and
#: f, g at x0 to argv[2]. With argv[1] == "hidden", before predyn is imported at all, every
#: open of the normative data file fails and predyn.validation cannot be imported: no module
#: can have read or cached the norms first, so a build that uses them fails or differs.
BUILD_NLP = r"""
import builtins, importlib.abc, io, sys
import numpy as np

if sys.argv[1] == "hidden":
    real_open = io.open

    def hidden_open(file, *args, **kwargs):
        if "normative_gait" in str(file):
            raise FileNotFoundError(file)
        return real_open(file, *args, **kwargs)

    builtins.open = io.open = hidden_open

    class NoValidation(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path, target=None):
            if name == "predyn.validation" or name.startswith("predyn.validation."):
                raise ImportError(f"{name} is hidden")
            return None

    sys.meta_path.insert(0, NoValidation())

import casadi as ca

from predyn.config import load_config
from predyn.tasks.walk import run as walk

pred = walk.build(load_config("configs/walk_sagittal.yaml"), None, log=None)
nlp = pred.study.transcription.transcribe(pred.problem, walk.kinematic_guess(pred))
f, g = ca.Function("fg", [nlp.x], [nlp.f, nlp.g])(nlp.x0)
np.savez(sys.argv[2], x0=nlp.x0, lbx=nlp.lbx, ubx=nlp.ubx, lbg=nlp.lbg, ubg=nlp.ubg,
         f=np.asarray(f).ravel(), g=np.asarray(g).ravel())
if sys.argv[1] == "hidden":
    assert not any(m.startswith("predyn.validation") for m in sys.modules)
"""


def _run(script: str, *args: str) -> subprocess.CompletedProcess:
    """``script`` in a fresh interpreter at the repository root, predyn importable."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    return subprocess.run([sys.executable, "-c", script, *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600)


def _sagittal_nlp(tmp_path: Path, mode: str) -> dict[str, np.ndarray]:
    """x0, bounds and f, g at x0 of the shipped sagittal walk's NLP, built in a fresh process
    (``mode``: ``"normal"`` or ``"hidden"``, see :data:`BUILD_NLP`)."""
    out = tmp_path / f"{mode}.npz"
    run = _run(BUILD_NLP, mode, str(out))
    assert run.returncode == 0, run.stderr[-2000:]
    with np.load(out) as data:
        return {k: np.array(data[k]) for k in data.files}


def test_the_hidden_mode_hides_the_norms() -> None:
    """The hidden mode can make a build fail: in it the validation package cannot be imported
    and the norms' file cannot be read (so the equality below is not a mode hiding nothing)."""
    probe = BUILD_NLP.split("import casadi")[0] + """
from predyn.errors import InputError
try:
    import predyn.validation
except ImportError:
    print("no-import")
sys.meta_path.pop(0)  # let the loader itself be imported, to try the file
from predyn.validation import norms
try:
    norms.load_norms()
except InputError:
    print("no-file")
"""
    run = _run(probe, "hidden")
    assert run.stdout.split() == ["no-import", "no-file"], run.stderr[-2000:]


def test_walk_nlp_does_not_change_without_the_normative_data(tmp_path) -> None:
    """The norms validate, they do not drive: built in a process where the data file cannot
    be opened and predyn.validation cannot be imported from the start, the NLP is the same to
    the last bit as the normal build's."""
    normal = _sagittal_nlp(tmp_path, "normal")
    hidden = _sagittal_nlp(tmp_path, "hidden")
    assert normal.keys() == hidden.keys()
    for key in normal:
        np.testing.assert_array_equal(normal[key], hidden[key], err_msg=key)
