"""Compile a CasADi Function (and its Jacobian) to a shared library, cached on disk by hash.

``compile_function(f)`` generates C for ``f`` and for ``jac_<name>`` (= ``f.jacobian()``, which
is where ``casadi.external`` looks for the derivative), compiles it with
``gcc -shared -fPIC -O1``, and loads it back as an external Function with f's signature. The
library lives in ``cache_dir`` (default ``$PREDYN_CACHE_DIR`` or ``~/.cache/predyn``) under a
name carrying the sha256 of the C source (or of a caller's fingerprint of the function,
``key``), the compiler and its flags, so the same function is compiled once per machine;
files are written to a temporary name and renamed into place, so concurrent processes never
load a half-written library.

Compile the dynamics, not the optimization problem: an NLP's own code is large, changes with
every problem, and IPOPT spends its time in the linear solver anyway.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from functools import cache
from pathlib import Path

import casadi as ca

from predyn.errors import PredynError

#: Flags always passed besides the optimization level. ``-fno-math-errno`` lets gcc fuse
#: ``sin(x)``/``cos(x)`` into one ``sincos`` (half the cost of the joint rotations) and inline
#: ``sqrt``; the values computed are the same.
BASE_FLAGS = ("-shared", "-fPIC", "-fno-math-errno")

_COMPILABLE = ("SXFunction", "MXFunction")


class CompilationError(PredynError):
    """The C compiler is missing or failed on the generated code."""


def default_cache_dir() -> Path:
    """``$PREDYN_CACHE_DIR`` if set, else ``~/.cache/predyn``."""
    env = os.environ.get("PREDYN_CACHE_DIR")
    return Path(env).expanduser() if env else Path.home() / ".cache" / "predyn"


@cache
def _compiler() -> tuple[str, str]:
    """Path and version line of the C compiler (``$CC`` or gcc)."""
    cc = shutil.which(os.environ.get("CC", "gcc"))
    if cc is None:
        raise CompilationError("no C compiler found (install gcc or set $CC)")
    out = subprocess.run([cc, "--version"], capture_output=True, text=True, check=False)
    return cc, (out.stdout.splitlines() or [""])[0]


def generate_source(f: ca.Function, derivative_order: int = 1) -> str:
    """C source holding ``f`` and, for order >= 1, ``jac_<name>`` (order 2: ``jac_jac_<name>``)."""
    cg = ca.CodeGenerator(f"{f.name()}.c", {"with_header": False, "casadi_real": "double"})
    g = f
    cg.add(g)
    for _ in range(derivative_order):
        g = g.jacobian()
        cg.add(g)
    return cg.dump()


def compile_function(f: ca.Function, *, cache_dir: Path | str | None = None,
                     opt_level: str = "-O1", derivative_order: int = 1,
                     on_build: Callable[[Path], None] | None = None,
                     key: str | Callable[[], str] | None = None, tag: str = "",
                     build: bool = True) -> ca.Function | None:
    """Compiled ``casadi.external`` equal to ``f``, with its Jacobian ``jac_<name>`` inside.

    Args:
        f: an SX or MX Function (the dynamics, a kinematic map, ...; not an NLP solver).
        cache_dir: where libraries are kept (see :func:`default_cache_dir`).
        opt_level: gcc optimization flag. ``-O1`` compiles large SX graphs several times
            faster than ``-O2``/``-O3`` and runs them about as fast.
        derivative_order: 0 (f only), 1 (+ ``jac_<name>``, what an NLP Jacobian needs) or 2
            (+ ``jac_jac_<name>``, for exact Hessians through the external; large).
        on_build: called with the library's path just before the compiler runs (not when
            the library is cached): to tell the user about a wait.
        key: a fingerprint of everything ``f``'s code follows from, to name the library by
            instead of its generated C, which is then generated only when the library is
            missing (for functions whose C takes seconds to generate: a per-point Hessian of
            human55's dynamics, 327 k instructions, ~1 s). The caller answers for it. A
            callable is called only when needed (see ``tag``).
        tag: a cheap trait of the function, put into the library's name: without ``build``,
            a cache holding no library of that name and tag is a miss before ``key`` is
            computed.
        build: False: only load a library the cache already has; None when it has none.

    A second call with the same function and flags loads the cached library and compiles
    nothing.
    """
    if f.class_name() not in _COMPILABLE:
        raise CompilationError(
            f"compile_function takes an SX or MX Function, got {f.class_name()} {f.name()!r} "
            "(compile the dynamics, not the NLP)")
    if derivative_order not in (0, 1, 2):
        raise ValueError(f"derivative_order must be 0, 1 or 2, got {derivative_order}")
    folder = Path(cache_dir).expanduser() if cache_dir is not None else default_cache_dir()
    stem = f"{f.name()}_{tag}" if tag else f.name()
    if not build and tag and not any(folder.glob(f"{stem}_*.so")):
        return None  # (without computing the key)
    cc, version = _compiler()
    flags = [*BASE_FLAGS, opt_level]
    source = generate_source(f, derivative_order) if key is None else None
    identity = source if source is not None else (
        f"key {derivative_order} {key() if callable(key) else key}")
    digest = hashlib.sha256("\n".join([identity, cc, version, *flags]).encode()).hexdigest()
    library = folder / f"{stem}_{digest[:20]}.so"
    if not library.is_file():
        if not build:
            return None
        folder.mkdir(parents=True, exist_ok=True)
        if on_build is not None:
            on_build(library)
        _build(source or generate_source(f, derivative_order), library, cc, flags)
    return ca.external(f.name(), str(library))


def _build(source: str, library: Path, cc: str, flags: list[str]) -> None:
    folder = library.parent
    c_file = library.with_suffix(".c")
    fd, tmp_c = tempfile.mkstemp(dir=folder, prefix=f".{library.stem}.", suffix=".c")
    with os.fdopen(fd, "w") as out:
        out.write(source)
    fd, tmp_so = tempfile.mkstemp(dir=folder, prefix=f".{library.stem}.", suffix=".so")
    os.close(fd)
    try:
        proc = subprocess.run([cc, *flags, tmp_c, "-o", tmp_so, "-lm"],
                              capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            tail = "\n".join(proc.stderr.strip().splitlines()[-5:])
            raise CompilationError(f"{cc} failed on the code of {library.stem}:\n{tail}")
        os.chmod(tmp_so, 0o755)
        os.replace(tmp_so, library)  # atomic: readers see no library or a whole one
        os.replace(tmp_c, c_file)  # kept beside the library for inspection
    finally:
        for tmp in (tmp_c, tmp_so):
            if os.path.exists(tmp):
                os.unlink(tmp)
