"""Files written atomically: to a temporary file beside the target, then renamed over it, so an
interrupted write never leaves a truncated file in place of a good one."""

from __future__ import annotations

import io
import os
import stat
import tempfile


def _umask() -> int:
    """The process umask, read without changing it where the system allows (Linux)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write(path, fill) -> None:
    """Write a file so that it is either the old one or the complete new one: ``fill(fh)``
    fills a temporary file beside ``path``, which is flushed to disk and renamed over it (the
    directory entry is synced too). The new file gets the old file's permissions, or those of
    an ordinary new file under the umask (0644 under 022), not the temporary file's 0600."""
    target = os.path.abspath(os.fspath(path))
    directory = os.path.dirname(target)
    try:
        mode = stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        mode = 0o666 & ~_umask()
    fd, tmp = tempfile.mkstemp(dir=directory, prefix="." + os.path.basename(target) + ".", suffix=".part")
    try:
        with os.fdopen(fd, "wb") as fh:
            fill(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException:
        os.unlink(tmp)
        raise
    dir_fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def write_text(path, fill) -> None:
    """Like :func:`write`, but ``fill`` receives a text stream (UTF-8, no newline
    translation, as the csv module wants)."""
    def binary(fh):
        text = io.TextIOWrapper(fh, encoding="utf-8", newline="")
        fill(text)
        text.flush()
        text.detach()
    write(path, binary)
