"""The README's Python example runs as written."""

import os
import re

from tests.conftest import ROOT


def test_readme_python_example_runs(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    code = code.replace('"models/pendulum.urdf"', repr(str(ROOT / "models" / "pendulum.urdf")))
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(code, "README.md", "exec"), scope)  # noqa: S102
    assert scope["solution"].converged
    assert abs(scope["solution"].objective - 0.009125) < 1e-5
    assert os.path.isfile(tmp_path / "out" / "my_pendulum" / "summary.json")
