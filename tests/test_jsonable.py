"""predyn.jsonable: strict JSON from records holding numpy values, paths and NaN."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from predyn.jsonable import jsonable


def test_numpy_paths_and_nan_become_strict_json():
    record = {"p": np.array([0.5, np.nan]), "eps": np.float64(math.inf), "n": np.int64(3),
              "folder": Path("best"), "pair": (1.0, float("nan")), "nested": [{"x": -math.inf}],
              "name": "walk", "none": None}
    out = jsonable(record)
    assert out == {"p": [0.5, None], "eps": None, "n": 3, "folder": "best",
                   "pair": [1.0, None], "nested": [{"x": None}], "name": "walk", "none": None}
    assert type(out["n"]) is int
    json.dumps(out, allow_nan=False)  # raises on any NaN left
    assert record["p"][1] != record["p"][1]  # the input is not changed
