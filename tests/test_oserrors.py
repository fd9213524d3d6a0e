"""predyn.oserrors: one wording of OS errors for the config loader and the output folder."""

from __future__ import annotations

import errno
import os
import stat

import pytest

from predyn.oserrors import file_kind, os_reason


@pytest.mark.parametrize("code,words", [
    (errno.ENOENT, "config file not found"),
    (errno.EACCES, "cannot read the config file (permission denied)"),
    (errno.EPERM, "cannot read the config file (permission denied)"),
    (errno.ENAMETOOLONG, "path too long (a part over 255 bytes or the whole over 4096)"),
    (errno.ENOTDIR, "config file not found (a part of the path is not a folder)"),
    (errno.ELOOP, "too many levels of symbolic links"),
    (errno.EIO, f"cannot read the config file: {os.strerror(errno.EIO)}"),
])
def test_reading_a_named_file_says_what_could_not_be_read(code, words):
    """The config loader's wording (tests/test_config_loader.py pins parts of it)."""
    assert os_reason(OSError(code, os.strerror(code)), "config file") == words


@pytest.mark.parametrize("code,words", [
    (errno.ENAMETOOLONG, "path too long"), (errno.ENOTDIR, "a part of the path is a file"),
    (errno.EACCES, "permission denied"), (errno.EROFS, "read-only file system"),
    (errno.ENOENT, "no such file or folder"), (errno.EIO, os.strerror(errno.EIO)),
])
def test_a_paths_problem_alone(code, words):
    reason = os_reason(OSError(code, os.strerror(code)))
    assert reason.startswith(words) and "config" not in reason


def test_an_oserror_without_errno_keeps_its_text():
    assert os_reason(OSError("odd")) == "odd"
    assert os_reason(OSError("odd"), "config file") == "cannot read the config file: odd"


@pytest.mark.parametrize("mode,kind", [
    (stat.S_IFREG, "a file"), (stat.S_IFCHR, "a character device"),
    (stat.S_IFBLK, "a block device"), (stat.S_IFIFO, "a FIFO (named pipe)"),
    (stat.S_IFSOCK, "a socket"), (stat.S_IFDIR, "a folder"), (0, "a special file"),
])
def test_file_kinds_have_their_article(mode, kind):
    assert file_kind(mode) == kind
