"""IPOPT multipliers of one NLP as the start of another with the same unknowns.

A warm start without multipliers can leave the KKT point it starts at: IPOPT starts the
duals at their defaults (z = 1, y from a least-squares estimate) and its first steps move
the primal point far from a solution of a nearby NLP (docs/walking.md, Mesh study: the
55-DOF walk at 48 intervals, 0.16673 s, started from its own motion without multipliers in
its NLP with negligible separation rows added, left for 0.17151 s). So a start carries
them even into an NLP whose constraints differ by whole blocks (a continuation that adds
a constraint set, e.g. the feet's separation):

    y_B[b] = y_A[a]  for each block b of B that is block a of A (same name, same rows,
                     in the same order),
    y_B[b] = 0       for a block B adds (its rows start inactive),
    z_B    = z_A     (the same unknowns, the same bounds' multipliers).

A block A has and B lacks is dropped. The blocks are matched as two sequences of (name,
rows) by longest common runs (``difflib``), since a name may repeat (one block per element
that adds rows of that kind). The result is a start, not an answer: IPOPT corrects wrong
duals in its first iterations, at the cost of those iterations.
"""

from __future__ import annotations

import zipfile
from difflib import SequenceMatcher
from pathlib import Path

import numpy as np

from predyn.atomic import atomic_write

#: keys of a multiplier set (``Solution.multipliers``) that carry its NLP's block layout
BLOCK_NAMES, BLOCK_ROWS = "g_block_names", "g_block_rows"
#: a multiplier set's file beside the ``solution.npz`` it belongs to (a library entry's, a
#: sweep point's)
MULTIPLIERS_FILE = "multipliers.npz"


def with_layout(lam_x: np.ndarray, lam_g: np.ndarray,
                blocks: list[tuple[str, int]] | None) -> dict[str, np.ndarray]:
    """A multiplier set: ``lam_x``, ``lam_g`` and, when known, the (name, rows) blocks of
    the NLP's g they belong to (arrays, so that the set saves to an ``.npz``)."""
    lam = {"lam_x": np.asarray(lam_x, float), "lam_g": np.asarray(lam_g, float)}
    if blocks is not None:
        lam[BLOCK_NAMES] = np.array([b[0] for b in blocks], dtype=str)
        lam[BLOCK_ROWS] = np.array([b[1] for b in blocks], dtype=int)
    return lam


def fitted(lam: dict[str, np.ndarray] | None, n_x: int, n_g: int,
           blocks: list[tuple[str, int]] | None) -> tuple[dict[str, np.ndarray] | None, int]:
    """``lam`` made to fit an NLP of ``n_x`` unknowns, ``n_g`` constraint rows in the
    blocks ``blocks``; (the set or None when it cannot fit, the number of rows started at
    zero).

    The same shape takes the set as it is (the same NLP, as a library entry's); otherwise
    the unknowns must be the same and both NLPs' blocks known, and at least one block must
    match (see the module docstring).
    """
    if lam is None or np.size(lam.get("lam_x", ())) != n_x:
        return None, 0
    lam_g = np.asarray(lam["lam_g"], float).reshape(-1)
    if lam_g.size == n_g:
        return lam, 0
    if blocks is None or BLOCK_NAMES not in lam or BLOCK_ROWS not in lam:
        return None, 0
    source = [(str(a), int(n)) for a, n in zip(lam[BLOCK_NAMES], lam[BLOCK_ROWS], strict=True)]
    if sum(n for _, n in source) != lam_g.size:
        return None, 0
    start_a = np.concatenate([[0], np.cumsum([n for _, n in source])]).astype(int)
    start_b = np.concatenate([[0], np.cumsum([n for _, n in blocks])]).astype(int)
    out = np.zeros(n_g)
    filled = 0
    for m in SequenceMatcher(None, source, blocks, autojunk=False).get_matching_blocks():
        if m.size == 0:
            continue
        a0, a1 = start_a[m.a], start_a[m.a + m.size]
        b0, b1 = start_b[m.b], start_b[m.b + m.size]
        out[b0:b1] = lam_g[a0:a1]
        filled += b1 - b0
    if filled == 0:
        return None, 0
    return with_layout(lam["lam_x"], out, blocks), int(n_g - filled)


def save(folder: str | Path, lam: dict[str, np.ndarray] | None) -> Path | None:
    """Write ``lam`` as ``folder/multipliers.npz`` (whole or not at all), beside the solution
    it belongs to; ``None`` removes a set left there by an earlier solve, so that a folder
    never pairs a solution with another solve's multipliers. Returns the file written."""
    path = Path(folder) / MULTIPLIERS_FILE
    if lam is None:
        path.unlink(missing_ok=True)
        return None
    return atomic_write(path, lambda fh: np.savez(fh, **lam), mode="wb")


def load(folder: str | Path) -> dict[str, np.ndarray] | None:
    """The multiplier set in ``folder`` (:func:`save`), with its NLP's block layout when it
    has one; None when there is none, it lacks ``lam_x`` or ``lam_g``, or it cannot be read
    (a set is only a start: the solve it would have started begins from the motion alone)."""
    path = Path(folder) / MULTIPLIERS_FILE
    if not path.is_file():
        return None
    try:
        with np.load(path) as data:
            if not {"lam_x", "lam_g"} <= set(data.files):
                return None
            return {k: np.asarray(data[k], float if k.startswith("lam_") else None)
                    for k in ("lam_x", "lam_g", BLOCK_NAMES, BLOCK_ROWS) if k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError):
        return None
