"""A predicted motion: trajectories at the collocation points, and what is known about them.

A :class:`Solution` knows nothing of the solver that made it: it is arrays plus metadata, writes
itself to a folder (``solution.npz``, ``summary.json``, ``trajectories.csv``) and reads itself
back, and evaluates the collocation interpolant between its points.
"""

from __future__ import annotations

import csv
import io
import json
import os
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from predyn.atomic import atomic_write, atomic_write_text
from predyn.errors import InputError
from predyn.solution.units import column, dof_unit
from predyn.transcription.hermite_simpson import interpolate, interpolate_quadratic

SOLUTION_FILE = "solution.npz"
SUMMARY_FILE = "summary.json"
TRAJECTORIES_FILE = "trajectories.csv"
#: name of the extra holding passive joint moments (nv, M), N m: in the equations of motion
#: next to tau, so the net joint moment (what inverse dynamics of the motion gives) is
#: tau + tau_passive.
PASSIVE_EXTRA = "tau_passive"


def read_summary(folder: str | Path) -> dict[str, object]:
    """``folder/summary.json`` as a dict, without loading the arrays of ``solution.npz``.

    A missing, unreadable or malformed file is an :class:`InputError` naming it.
    """
    path = Path(folder) / SUMMARY_FILE
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"cannot read: {getattr(exc, 'strerror', None) or exc}",
                         file=str(path)) from None
    if not isinstance(data, dict):
        raise InputError(f"expected a JSON object, got {type(data).__name__}", file=str(path))
    return data


def copy_solution(src: str | Path, dest: str | Path) -> Path:
    """Copy a solution folder's ``solution.npz`` and ``summary.json`` from ``src`` into
    ``dest`` (may be ``src``), the model's path relative to ``dest`` made again.

    A copied ``solution.npz`` keeps the model path relative to the folder it was saved in,
    which from another folder names nothing (the library's entries, solved in a temporary
    folder: the model was then found only by the absolute path of the machine that made
    them). The arrays are written as read; each file is written whole or not at all.
    """
    src, dest = Path(src), Path(dest)
    arrays = _read_arrays(src)
    meta = _pop_metadata(arrays, str(src / SOLUTION_FILE))
    model = _model_path(meta, src)
    meta.pop("model_relpath", None)
    if model:
        meta["model_path"] = model
    dest.mkdir(parents=True, exist_ok=True)
    _write_npz(dest, arrays, meta, model)
    summary = src / SUMMARY_FILE
    if summary.is_file() and summary.resolve() != (dest / SUMMARY_FILE).resolve():
        atomic_write_text(dest / SUMMARY_FILE, summary.read_text(encoding="utf-8"))
    return dest


@dataclass
class Solution:
    """Trajectories at the 2N+1 collocation points of [0, T] (SI units, radians).

    Attributes:
        t: (M,) times (s).
        q, v, a: (nq, M), (nv, M), (nv, M) generalized positions, velocities, accelerations.
        tau: (n_tau, M) joint torques of the actuated DOF (N m or N).
        dof_names: one name per velocity DOF; tau_names: names of the actuated DOF.
        controls: unknowns of force elements, name -> (n, M) (e.g. contact forces, N).
        extras: derived quantities at the points, name -> (n, M), for views and exports;
            by convention ``grf_<side>`` (3, M) ground reaction force on a foot (N, world
            frame) and ``cop_<side>`` (3, M) its centre of pressure (m, world frame);
            ``tau_passive`` (nv, M) passive joint moments (N m), see :data:`PASSIVE_EXTRA`.
        translations: the DOF that are translations (m, N); all others rotate (rad, N m).
        model_path: the URDF the motion belongs to (for playback), or None.
        converged: whether the solver reported success.
        status: the solver's status in its own words.
        objective: the performance measure's value (physical units of the measure).
        iterations, solve_time_s: solver effort.
        summary: further figures for ``summary.json`` (studies add theirs).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    dof_names: list[str]
    tau_names: list[str]
    controls: dict[str, np.ndarray] = field(default_factory=dict)
    extras: dict[str, np.ndarray] = field(default_factory=dict)
    translations: list[str] = field(default_factory=list)
    model_path: str | None = None
    root: str = "fixed"
    converged: bool = False
    status: str = ""
    objective: float = float("nan")
    iterations: int = 0
    solve_time_s: float = 0.0
    summary: dict[str, object] = field(default_factory=dict)
    #: the solver's multipliers in its scaled NLP (``lam_x``, ``lam_g``), kept in memory for a
    #: warm start of the same NLP (``Study.solve(multipliers=...)``); not written by ``save``
    multipliers: dict[str, np.ndarray] | None = field(default=None, repr=False, compare=False)

    @property
    def final_time(self) -> float:
        return float(self.t[-1])

    @property
    def actuated(self) -> np.ndarray:
        return np.array([self.dof_names.index(n) for n in self.tau_names], dtype=int)

    def tau_full(self) -> np.ndarray:
        """(nv, M) generalized forces with zeros at unactuated DOF."""
        full = np.zeros((len(self.dof_names), self.t.size))
        full[self.actuated] = self.tau
        return full

    def sample(self, times: np.ndarray) -> dict[str, np.ndarray]:
        """q, v (cubic) and a, tau, controls (quadratic) interpolated at ``times`` (s).

        The same interpolants as the transcription's, so this is the motion between points
        exactly as the optimization saw it. Also usable as an initial guess of another solve.

        Refuses to extrapolate: a time outside [0, T] (beyond rounding, 1e-9 T) is a
        ValueError naming the range; the cubic continued past T grows without bound.
        """
        times = np.asarray(times, dtype=float)
        if self.t.size < 3:
            raise ValueError("a solution needs at least one interval (3 points) to sample")
        tt = self.t
        t0, t1 = float(tt[0]), float(tt[-1])
        slack = 1e-9 * max(abs(t1), 1.0)
        outside = ~((times >= t0 - slack) & (times <= t1 + slack))  # NaN is outside too
        if outside.any():
            bad = float(times[outside].flat[0])
            raise ValueError(f"Solution.sample: expected times in [{t0:g}, {t1:g}] s (the "
                             f"solution's horizon), got {bad:g} s")
        times = np.clip(times, t0, t1)
        out = {
            "q": interpolate(times, tt, self.q, self.v),
            "v": interpolate(times, tt, self.v, self.a),
            "a": interpolate_quadratic(times, tt, self.a),
            "tau": interpolate_quadratic(times, tt, self.tau),
        }
        for name, u in self.controls.items():
            out[name] = interpolate_quadratic(times, tt, u)
        return out

    def resampled_guess(self, final_time: float):
        """A guess provider for another horizon: the motion stretched in time to ``final_time``.

        Velocities scale by T/T', accelerations by (T/T')^2; torques keep their values.
        """
        ratio = self.final_time / final_time

        def provider(times: np.ndarray) -> dict[str, np.ndarray]:
            s = self.sample(np.asarray(times) * ratio)
            s["v"] = s["v"] * ratio
            s["a"] = s["a"] * ratio**2
            return s

        return provider

    # -- files --------------------------------------------------------------------------------
    def metadata(self) -> dict[str, object]:
        return {"dof_names": self.dof_names, "tau_names": self.tau_names,
                "translations": self.translations, "model_path": self.model_path, "root": self.root,
                "converged": self.converged, "status": self.status,
                "objective": self.objective, "iterations": self.iterations,
                "solve_time_s": self.solve_time_s, "final_time": self.final_time,
                "controls": sorted(self.controls), "extras": sorted(self.extras),
                "summary": self.summary}

    def save(self, folder: str | Path) -> Path:
        """Write ``solution.npz``, ``summary.json`` and ``trajectories.csv`` into ``folder``."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        arrays = {"t": self.t, "q": self.q, "v": self.v, "a": self.a, "tau": self.tau}
        arrays.update({f"control__{k}": v for k, v in self.controls.items()})
        arrays.update({f"extra__{k}": v for k, v in self.extras.items()})
        _write_npz(folder, arrays, self.metadata(), self.model_path)
        summary = {"converged": self.converged, "status": self.status,
                   "objective": self.objective, "iterations": self.iterations,
                   "solve_time_s": self.solve_time_s, "final_time": self.final_time,
                   **self.summary}
        atomic_write_text(folder / SUMMARY_FILE,
                          json.dumps(summary, indent=2, default=_json_default) + "\n")
        atomic_write_text(folder / TRAJECTORIES_FILE, self.trajectory_csv())
        return folder

    def trajectory_csv(self) -> str:
        """The trajectories as CSV: ``time[s]``, then ``q_<dof>[rad]`` (or ``[m]``), v, a, tau
        and, with passive joint moments, ``tau_passive_<dof>[Nm]``."""
        buf = io.StringIO()
        w = csv.writer(buf)
        header = [column("time", "s")]
        for quantity, names in (("q", self.dof_names), ("v", self.dof_names),
                                ("a", self.dof_names), ("tau", self.tau_names)):
            header += [column(f"{quantity}_{n}", dof_unit(quantity, n in self.translations))
                       for n in names]
        rows = [self.t[None, :], self.q, self.v, self.a, self.tau]
        passive = self.extras.get(PASSIVE_EXTRA)
        if passive is not None:  # the net joint moment is tau + tau_passive
            header += [column(f"tau_passive_{n}", dof_unit("tau", n in self.translations))
                       for n in self.tau_names]
            rows.append(passive[self.actuated])
        w.writerow(header)
        data = np.vstack(rows)
        for row in data.T:
            w.writerow([f"{x:.10g}" for x in row])
        return buf.getvalue()

    @classmethod
    def load(cls, folder: str | Path) -> Solution:
        """Read a folder written by :meth:`save`.

        Anything but a complete, consistent ``solution.npz`` is an :class:`InputError` naming
        the file: a missing or truncated file, a missing array or metadata key, arrays whose
        shapes do not fit (q (nq, M), v, a (nv, M), tau (n_tau, M), t (M,) increasing), or
        values that are not finite (extras may hold NaN where they are undefined).
        """
        folder = Path(folder)
        return cls._from_arrays(_read_arrays(folder), folder, str(folder / SOLUTION_FILE))

    @classmethod
    def _from_arrays(cls, arrays: dict[str, np.ndarray], folder: Path, file: str) -> Solution:
        def fail(message: str) -> InputError:
            return InputError(message, file=file)

        meta = _pop_metadata(arrays, file)
        for key in ("t", "q", "v", "a", "tau"):
            if key not in arrays:
                raise fail(f"expected an array {key!r}")
        try:
            dof_names = [str(n) for n in meta["dof_names"]]
            tau_names = [str(n) for n in meta["tau_names"]]
            controls = {k: arrays[f"control__{k}"] for k in meta.get("controls", [])}
            extras = {k: arrays[f"extra__{k}"] for k in meta.get("extras", [])}
            fields = dict(converged=bool(meta["converged"]), status=str(meta["status"]),
                          objective=float(meta["objective"]),
                          iterations=int(meta["iterations"]),
                          solve_time_s=float(meta["solve_time_s"]),
                          summary=dict(meta.get("summary", {})),
                          root=str(meta.get("root", "fixed")),
                          translations=[str(n) for n in meta.get("translations", [])])
        except KeyError as exc:
            raise fail(f"expected the key {exc.args[0]!r} in the metadata") from None
        except (TypeError, ValueError) as exc:
            raise fail(f"metadata of the wrong type: {_first_line(exc)}") from None
        t = arrays["t"]
        if t.ndim != 1 or t.size < 1 or not np.issubdtype(t.dtype, np.number):
            raise fail(f"expected t of shape (M,), got {t.shape}")
        m, nv = t.size, len(dof_names)
        if tau_names and not set(tau_names) <= set(dof_names):
            raise fail("expected tau_names among dof_names")
        expected = {"t": (m,), "v": (nv, m), "a": (nv, m), "tau": (len(tau_names), m)}
        q = arrays["q"]
        if q.ndim != 2 or q.shape[1] != m:
            raise fail(f"expected q of shape (nq, {m}), got {q.shape}")
        every = {"q": q, **{k: arrays[k] for k in expected}, **controls, **extras}
        for key, value in every.items():
            shape = expected.get(key)
            if shape is not None and value.shape != shape:
                raise fail(f"expected {key} of shape {shape}, got {value.shape}")
            if key not in expected and key != "q" and (value.ndim != 2 or value.shape[1] != m):
                raise fail(f"expected {key} of shape (n, {m}), got {value.shape}")
            if not np.issubdtype(value.dtype, np.number):
                raise fail(f"expected numbers in {key}")
            # Derived extras may be undefined at some points (the centre of pressure of a
            # foot in the air is NaN); the motion itself must be finite.
            finite = np.isfinite(value) | (np.isnan(value) if key in extras else False)
            if not np.all(finite):
                raise fail(f"expected finite numbers in {key}")
        if m > 1 and not np.all(np.diff(t) > 0):
            raise fail("expected increasing times t")
        return cls(t=t, q=q, v=arrays["v"], a=arrays["a"], tau=arrays["tau"],
                   dof_names=dof_names, tau_names=tau_names, controls=controls, extras=extras,
                   model_path=_model_path(meta, folder), **fields)


def _read_arrays(folder: Path) -> dict[str, np.ndarray]:
    """Every entry of ``folder/solution.npz`` (the metadata among them); a missing,
    truncated or corrupt file is an :class:`InputError` naming it."""
    path = folder / SOLUTION_FILE
    if not path.is_file():
        raise InputError(f"not a predyn output folder (no {SOLUTION_FILE})", file=str(folder))
    try:
        with np.load(path, allow_pickle=False) as data:
            return {k: np.array(data[k]) for k in data.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
        raise InputError(f"not a readable {SOLUTION_FILE} (truncated or corrupt: "
                         f"{_first_line(exc)})", file=str(path)) from None


def _pop_metadata(arrays: dict[str, np.ndarray], file: str) -> dict[str, object]:
    """The JSON metadata entry of a ``solution.npz``'s arrays, taken out of them; an
    :class:`InputError` naming ``file`` when it is missing or not a JSON mapping."""
    try:
        meta = json.loads(str(arrays.pop("metadata")))
    except KeyError:
        raise InputError("expected a 'metadata' entry", file=file) from None
    except (json.JSONDecodeError, ValueError):
        raise InputError("expected JSON metadata", file=file) from None
    if not isinstance(meta, dict):
        raise InputError("expected JSON metadata (a mapping)", file=file)
    return meta


def _write_npz(folder: Path, arrays: dict[str, np.ndarray], metadata: dict[str, object],
               model_path: str | None) -> None:
    """``folder/solution.npz`` (whole or not at all): the arrays and the metadata, with the
    model's path relative to the folder too, so that a model written into the output folder
    (a generated URDF) is found again after the folder is moved or renamed."""
    if model_path:
        metadata = {**metadata, "model_relpath": os.path.relpath(model_path, folder.resolve())}
    text = json.dumps(metadata, default=_json_default)
    atomic_write(folder / SOLUTION_FILE,
                 lambda fh: np.savez(fh, metadata=np.array(text), **arrays), mode="wb")


def _model_path(meta: dict[str, object], folder: Path) -> str | None:
    """The model file: relative to the folder when it is there (the folder moved), else the
    absolute path it was saved with."""
    rel = meta.get("model_relpath")
    if isinstance(rel, str):
        candidate = folder / rel
        if candidate.is_file():
            return str(candidate.resolve())
    path = meta.get("model_path")
    return str(path) if path else None


def _first_line(exc: BaseException) -> str:
    """The first sentence of an exception's message (numpy's go on with advice)."""
    text = str(exc).strip()
    return text.splitlines()[0].split(". ")[0] if text else type(exc).__name__


def _json_default(obj: object) -> object:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot write {type(obj).__name__} to JSON")


def with_earlier(solution: Solution, earlier: Solution, stage: str) -> Solution:
    """``solution`` with ``earlier``, the solve it was started from, on record as ``stage``
    (``summary["earlier_solves"]``, in the order they ran: ``earlier``'s own first), so that
    a run's report counts every solve's iterations, not the last one's alone."""
    if not earlier.converged:
        stage = f"{stage} (not converged)"
    record = {"stage": stage, "status": earlier.status, "iterations": int(earlier.iterations),
              "solve_time_s": float(earlier.solve_time_s),
              "objective": float(earlier.objective)}
    solution.summary["earlier_solves"] = (list(earlier.summary.get("earlier_solves", []))
                                          + [record]
                                          + list(solution.summary.get("earlier_solves", [])))
    return solution
