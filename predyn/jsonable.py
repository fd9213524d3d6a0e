"""Strict JSON from predyn's records: the one conversion of numpy values, paths and NaN."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def jsonable(obj: object) -> object:
    """``obj`` ready for ``json.dumps(..., allow_nan=False)``.

    Dicts, lists and tuples are copied through; numpy arrays become lists and numpy scalars
    Python numbers; paths become strings; every NaN or infinity (a figure with nothing to
    measure, a failed solve) becomes None (JSON null). Anything else is returned as it is.
    """
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return jsonable(obj.item())
    if isinstance(obj, Path):
        return str(obj)
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj
