"""Which implementation builds the symbolic dynamics: predyn's own, or ``pinocchio.casadi``.

``pinocchio.casadi`` (Pinocchio's C++ algorithms templated on ``casadi::SX``) exists in the
conda-forge and ROS builds of Pinocchio but not in the ``pin`` wheels on PyPI. Both backends
give a ``casadi.Function`` of the same signature; predyn's is the one the tests prove equal to
``pin.rnea`` on this machine.
"""

from __future__ import annotations

import importlib
from functools import cache
from typing import Literal

import casadi as ca
import pinocchio as pin

from predyn.errors import ModelError

Backend = Literal["auto", "predyn", "pinocchio"]
BACKENDS = ("auto", "predyn", "pinocchio")


@cache
def pinocchio_casadi_available() -> bool:
    """True when ``import pinocchio.casadi`` works (conda/ROS builds of Pinocchio)."""
    try:
        importlib.import_module("pinocchio.casadi")
    except ImportError:
        return False
    return True


def resolve_backend(backend: str) -> Literal["predyn", "pinocchio"]:
    """Map ``"auto" | "predyn" | "pinocchio"`` to the implementation that will be used."""
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "predyn":
        return "predyn"
    if backend == "pinocchio":
        if not pinocchio_casadi_available():
            raise ModelError(
                "backend='pinocchio' needs pinocchio.casadi, which the PyPI 'pin' wheel does "
                f"not ship (installed pinocchio {pin.__version__}); install Pinocchio from "
                "conda-forge, or use backend='predyn' or 'auto'")
        return "pinocchio"
    return "pinocchio" if pinocchio_casadi_available() else "predyn"


def pinocchio_rnea(model: pin.Model, q: ca.SX, v: ca.SX, a: ca.SX,
                   fext: ca.SX | None = None) -> ca.SX:
    """tau from ``pinocchio.casadi.rnea`` (conda API), same arguments as ``rnea_expression``.

    Pinocchio's ``fext`` is a list of njoints forces including the universe's; predyn's is a
    6 x (njoints-1) matrix without it, hence the zero prepended.
    """
    cpin = importlib.import_module("pinocchio.casadi")
    cmodel = cpin.Model(model)
    cdata = cmodel.createData()
    if fext is None:
        return cpin.rnea(cmodel, cdata, q, v, a)
    forces = cpin.StdVec_Force()
    forces.append(cpin.Force.Zero())
    for j in range(1, model.njoints):
        forces.append(cpin.Force(fext[0:3, j - 1], fext[3:6, j - 1]))
    return cpin.rnea(cmodel, cdata, q, v, a, forces)
