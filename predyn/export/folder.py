"""A prediction folder's files for other tools: :func:`export`."""

from __future__ import annotations

import importlib.util
from pathlib import Path

from predyn.errors import InputError
from predyn.export import FORMATS
from predyn.export.c3d import write_c3d
from predyn.export.loads import contact_forces, segment_loads, write_loads
from predyn.export.markers import frame_markers, marker_positions, virtual_markers
from predyn.export.motion import write_coordinates, write_torques
from predyn.export.osim import write_osim
from predyn.export.sampling import even_samples
from predyn.export.trc import write_trc
from predyn.skeleton import Skeleton
from predyn.solution import Solution, read_summary
from predyn.solution.cycle import cycle_folder

#: name of a Solution control holding 3-D point forces (N, world) at ``contact_frames``.
CONTACT_CONTROL = "contact"


def chosen_formats(formats: list[str], key: str = "--format") -> list[str]:
    """The formats to write (``"all"`` expanded), or an InputError for one that cannot be
    written here; checked before anything is written (and, in ``predict``, before the solve)."""
    chosen = list(FORMATS) if "all" in formats else list(dict.fromkeys(formats))
    for f in chosen:
        if f not in FORMATS:
            raise InputError(f"expected one of {', '.join([*FORMATS, 'all'])}, got {f!r}",
                             key=key)
    if "c3d" in chosen and importlib.util.find_spec("ezc3d") is None:
        raise InputError("the c3d format needs the ezc3d package: pip install "
                         "'predyn[opensim]'", key=key)
    return chosen


def export(folder: str | Path, formats: list[str], out: str | Path | None = None,
           refine: int = 2) -> list[Path]:
    """Write ``formats`` (keys of :data:`FORMATS`, or ``"all"``) of the prediction in ``folder``.

    The motion is the full gait cycle when there is one, sampled evenly at ``refine`` samples
    per collocation-point spacing (:func:`predyn.export.sampling.even_samples`). Returns the
    files written (into ``out``, default ``folder/export``).
    """
    folder = Path(folder)
    chosen = chosen_formats(formats)
    solution = Solution.load(cycle_folder(folder))
    if not solution.model_path or not Path(solution.model_path).is_file():
        raise InputError(f"the model of this prediction is not found ({solution.model_path})",
                         file=str(folder / "solution.npz"), key="model_path")
    skeleton = Skeleton.from_urdf(solution.model_path)
    out = Path(out) if out is not None else folder / "export"
    samples = even_samples(solution, refine)
    points = None  # the contact points' forces and positions, evaluated once for all formats
    if CONTACT_CONTROL in solution.controls and ("mot" in chosen or "c3d" in chosen):
        # the cycle's summary may lack the foot points: the walk's own summary.json has them
        frames = solution.summary.get("contact_frames") or \
            read_summary(folder).get("contact_frames", [])
        if frames:
            points = contact_forces(skeleton, frame_markers(skeleton, frames),
                                    samples.controls[CONTACT_CONTROL], samples.q)
    markers = virtual_markers(skeleton)
    written: list[Path] = []
    if "osim" in chosen:
        written.append(write_osim(out / "model.osim", skeleton, markers))
    if "mot" in chosen:
        written.append(write_coordinates(out / "coordinates.mot", samples,
                                         solution.dof_names, skeleton.translations))
        written.append(write_torques(out / "torques.sto", samples, solution.dof_names,
                                     skeleton.translations))
        if samples.tau_passive.any():
            written.append(write_torques(out / "active_torques.sto", samples,
                                         solution.dof_names, skeleton.translations,
                                         active=True))
        if points is not None:
            written += write_loads(out / "grf.mot", out / "external_loads.xml", samples.t,
                                   segment_loads(points))
    labels = [m.name for m in markers]
    if "trc" in chosen or "c3d" in chosen:
        positions = marker_positions(skeleton, markers, samples.q)
    if "trc" in chosen:
        written.append(write_trc(out / "markers.trc", samples.t, labels, positions))
    if "c3d" in chosen:
        feet = [] if points is None else segment_loads(
            points, group=lambda c: c.frame.split("_", 1)[0] + "_foot")
        written.append(write_c3d(out / "motion.c3d", samples.t, labels, positions, feet))
    return written
