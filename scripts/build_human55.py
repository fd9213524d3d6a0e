"""Regenerate the committed models: models/human55.urdf, models/sagittal.urdf,
models/sagittal_arms.urdf (default subject 1.75 m, 75 kg).

    python scripts/build_human55.py [--stature M] [--mass KG] [--out-dir DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from predyn.skeleton.human55 import DEFAULT_MASS, DEFAULT_STATURE, write_human55, write_sagittal


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stature", type=float, default=DEFAULT_STATURE)
    parser.add_argument("--mass", type=float, default=DEFAULT_MASS)
    parser.add_argument("--out-dir", type=Path,
                        default=Path(__file__).resolve().parents[1] / "models")
    args = parser.parse_args(argv)
    for path in (write_human55(args.out_dir / "human55.urdf", args.stature, args.mass),
                 write_sagittal(args.out_dir / "sagittal.urdf", args.stature, args.mass),
                 write_sagittal(args.out_dir / "sagittal_arms.urdf", args.stature, args.mass,
                                arms=True)):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
