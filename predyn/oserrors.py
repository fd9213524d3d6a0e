"""OS errors in words: the one wording of a failed ``stat``/``open``/``scandir`` for every
one-line error (config files, output folders), without the path (the caller names it)."""

from __future__ import annotations

import errno
import stat

#: errno -> (the path's problem, the same when reading a named kind of file ``{what}``).
_REASONS: dict[int, tuple[str, str]] = {
    errno.ENOENT: ("no such file or folder", "{what} not found"),
    errno.EACCES: ("permission denied", "cannot read the {what} (permission denied)"),
    errno.EPERM: ("permission denied", "cannot read the {what} (permission denied)"),
    errno.ENAMETOOLONG: ("path too long (a part over 255 bytes or the whole over 4096)",
                         "path too long (a part over 255 bytes or the whole over 4096)"),
    errno.ENOTDIR: ("a part of the path is a file, not a folder",
                    "{what} not found (a part of the path is not a folder)"),
    errno.ELOOP: ("too many levels of symbolic links", "too many levels of symbolic links"),
    errno.EROFS: ("read-only file system", "cannot read the {what}: read-only file system"),
}

#: File types other than a folder, with their article, in the order they are tested.
_KINDS = ((stat.S_ISREG, "a file"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISSOCK, "a socket"), (stat.S_ISDIR, "a folder"))


def os_reason(exc: OSError, what: str | None = None) -> str:
    """``exc`` in words. With ``what`` (e.g. ``"config file"``) the words say what could not
    be read ("config file not found"); without, they describe the path's problem alone."""
    known = _REASONS.get(exc.errno) if exc.errno is not None else None
    if known is not None:
        return known[0] if what is None else known[1].format(what=what)
    words = exc.strerror or str(exc)
    return words if what is None else f"cannot read the {what}: {words}"


def file_kind(mode: int) -> str:
    """What an ``st_mode`` is, with its article: "a file", "a FIFO (named pipe)", ..."""
    return next((name for test, name in _KINDS if test(mode)), "a special file")
