"""Solution files: a corrupt solution.npz is an InputError naming the file; sample refuses to
extrapolate; a model inside the folder is found after the folder moves, and after a copy."""

from __future__ import annotations

import io
import json
import shutil
import zipfile

import numpy as np
import pytest

from predyn.errors import InputError
from predyn.solution import Solution, copy_solution
from tests.conftest import MODELS


def _solution(model_path=str(MODELS / "pendulum.urdf")) -> Solution:
    t = np.linspace(0.0, 0.4, 5)
    return Solution(t=t, q=np.sin(t)[None], v=np.cos(t)[None], a=-np.sin(t)[None],
                    tau=np.ones((1, 5)), dof_names=["pivot"], tau_names=["pivot"],
                    extras={"cop_left": np.full((3, 5), np.nan)}, model_path=model_path,
                    converged=True, status="Solve_Succeeded", objective=1.0)


def _rewrite(folder, **change):
    """solution.npz with entries replaced (None: removed)."""
    path = folder / "solution.npz"
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    for k, v in change.items():
        if v is None:
            arrays.pop(k)
        else:
            arrays[k] = v
    np.savez(path, **arrays)


def _meta(folder, **change):
    with np.load(folder / "solution.npz") as data:
        meta = json.loads(str(data["metadata"]))
    meta.update(change)
    return np.array(json.dumps(meta))


def test_round_trip_keeps_nan_extras(tmp_path):
    _solution().save(tmp_path)
    back = Solution.load(tmp_path)
    assert np.array_equal(back.q, _solution().q) and np.isnan(back.extras["cop_left"]).all()


@pytest.mark.parametrize("corrupt,expected", [
    (lambda f: (f / "solution.npz").write_bytes((f / "solution.npz").read_bytes()[:300]),
     "truncated or corrupt"),
    (lambda f: (f / "solution.npz").write_bytes(b""), "truncated or corrupt"),
    (lambda f: (f / "solution.npz").write_text("not a zip"), "truncated or corrupt"),
    (lambda f: _rewrite(f, q=None), "expected an array 'q'"),
    (lambda f: _rewrite(f, metadata=None), "'metadata'"),
    (lambda f: _rewrite(f, metadata=np.array("{")), "JSON"),
    (lambda f: _rewrite(f, metadata=_meta(f, dof_names=None)), "wrong type"),
    (lambda f: _rewrite(f, metadata=_meta(f, extras=["missing"])), "'extra__missing'"),
    (lambda f: _rewrite(f, v=np.zeros((2, 5))), "expected v of shape (1, 5)"),
    (lambda f: _rewrite(f, q=np.zeros((1, 4))), "expected q of shape"),
    (lambda f: _rewrite(f, tau=np.full((1, 5), np.inf)), "finite numbers in tau"),
    (lambda f: _rewrite(f, t=np.zeros(5)), "increasing times"),
    (lambda f: _rewrite(f, t=np.array(["a"] * 5)), "expected t of shape"),
])
def test_corrupt_files_are_one_input_error(tmp_path, corrupt, expected):
    _solution().save(tmp_path)
    corrupt(tmp_path)
    with pytest.raises(InputError) as info:
        Solution.load(tmp_path)
    assert expected in str(info.value) and "solution.npz" in str(info.value)
    assert "\n" not in str(info.value)


def test_a_pickle_inside_is_not_loaded(tmp_path):
    _solution().save(tmp_path)
    buf = io.BytesIO()
    np.save(buf, np.array([object()], dtype=object), allow_pickle=True)
    with zipfile.ZipFile(tmp_path / "solution.npz", "a") as z:
        z.writestr("evil.npy", buf.getvalue())
    with pytest.raises(InputError, match="truncated or corrupt"):
        Solution.load(tmp_path)


def test_sample_refuses_times_outside_the_horizon():
    sol = _solution()
    assert sol.sample(np.array([0.0, 0.4 + 1e-12]))["q"].shape == (1, 2)  # rounding is fine
    for t in (10.0, -0.1, np.nan):
        with pytest.raises(ValueError, match=r"expected times in \[0, 0.4\] s"):
            sol.sample(np.array([0.1, t]))


def test_a_model_in_the_folder_is_found_after_a_move(tmp_path):
    folder = tmp_path / "run"
    folder.mkdir()
    model = folder / "pendulum.urdf"
    model.write_text((MODELS / "pendulum.urdf").read_text())
    _solution(str(model)).save(folder)
    (folder / "cycle").mkdir()
    _solution(str(model)).save(folder / "cycle")
    moved = folder.rename(tmp_path / "moved")
    assert Solution.load(moved).model_path == str(moved / "pendulum.urdf")
    assert Solution.load(moved / "cycle").model_path == str(moved / "pendulum.urdf")
    assert Solution.load(moved).model_path != str(model)


def test_a_copied_solution_finds_its_model_from_where_it_was_copied_to(tmp_path):
    """A solution saved in one folder and copied into another at another depth names its
    model relative to the copy: the tree moved (the old paths gone), the copy still finds
    the model; a plain file copy would name a path relative to the folder it came from."""
    tree = tmp_path / "tree"
    (tree / "models").mkdir(parents=True)
    model = tree / "models" / "pendulum.urdf"
    model.write_text((MODELS / "pendulum.urdf").read_text())
    _solution(str(model)).save(tree / "solved" / "in" / "here")
    copy_solution(tree / "solved" / "in" / "here", tree / "lib" / "entry")
    copy_solution(tree / "lib" / "entry", tree / "lib" / "entry")  # in place: the same
    shutil.copytree(tree / "solved" / "in" / "here", tree / "plain")  # the files as written
    moved = tree.rename(tmp_path / "moved")
    found = Solution.load(moved / "lib" / "entry")
    assert found.model_path == str(moved / "models" / "pendulum.urdf")
    assert Solution.load(moved / "plain").model_path == str(model)  # gone with the move
    np.testing.assert_array_equal(found.q, _solution().q)
    assert json.loads((moved / "lib" / "entry" / "summary.json").read_text())["converged"]


def test_a_copy_of_a_corrupt_solution_is_an_input_error(tmp_path):
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "solution.npz").write_bytes(b"not a zip")
    with pytest.raises(InputError, match="solution.npz"):
        copy_solution(tmp_path / "bad", tmp_path / "copy")
    assert not (tmp_path / "copy" / "solution.npz").exists()
