"""Reading and writing the files users hand us, so that no input hangs and no save loses work.

Reading: regular files only (a FIFO, a device, a directory, or a symlink to
one is refused without blocking), at most ``limit`` bytes read.
Writing: through a temporary file beside the target that names the process
writing it (``.NAME.<pid>.<random>.tmp``), fsync, then either an exclusive
hard link (a new file: of two writers racing for one name, one wins and the
other is told the file exists) or a rename (replacing). A temporary file left
by a writer that was killed is removed by ``clean_stale_temps`` (the next save
beside it, and the playground at start).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import stat
import time
from pathlib import Path

MAX_FILE_BYTES = 1 << 20  # [bytes] largest terrain file read (1 MiB)
STALE_AGE = 3600.0  # [s] a temporary file this old is stale even if its writer's pid is alive again
_TEMP = re.compile(r"\.(?P<name>.+)\.(?P<pid>\d+)\.[0-9a-f]{12}\.tmp")


class NotRegularFile(OSError):
    """The path names something other than a regular file (FIFO, device, directory, socket)."""


class FileTooLarge(OSError):
    """The file is larger than the limit asked for."""


def read_bounded(path: str | Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of the regular file ``path`` (symlinks followed), at most ``limit`` of them.

    Opens without blocking (a FIFO with no writer would otherwise wait
    forever), checks the opened file itself is regular (no race with a rename),
    and reads at most ``limit + 1`` bytes, so ``/dev/zero`` or a growing file
    cannot exhaust memory. Raises ``NotRegularFile``, ``FileTooLarge`` or another
    ``OSError``.
    """
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise NotRegularFile(f"not a regular file (a {_kind(mode)})")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 16, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            raise FileTooLarge(f"larger than {limit} bytes")
        return b"".join(chunks)
    finally:
        os.close(fd)


def _kind(mode: int) -> str:
    kinds = [(stat.S_ISDIR, "directory"), (stat.S_ISFIFO, "FIFO"), (stat.S_ISCHR, "character device")]
    kinds += [(stat.S_ISBLK, "block device"), (stat.S_ISSOCK, "socket")]
    return next((name for test, name in kinds if test(mode)), "special file")


def temp_path(path: Path) -> Path:
    """A fresh temporary name beside ``path`` that says which process writes it."""
    return path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(6)}.tmp")


def write_atomic(path: str | Path, text: str | bytes, *, overwrite: bool, mode: int = 0o666) -> None:
    """Write ``text`` (UTF-8 text, or bytes as they are) to ``path`` so a reader sees the old file or the whole
    new one, never a part.

    With ``overwrite`` False the file must not exist: the temporary file is
    hard-linked to ``path`` (atomic exclusive create; ``FileExistsError`` if
    another writer got there first). With ``overwrite`` True it is renamed
    over ``path``; a device or FIFO there (/dev/null) is written into instead
    (``write_into``), never replaced. The temporary file is gone afterwards, whatever happens
    short of the process being killed (then ``clean_stale_temps`` removes it).
    """
    path = Path(path)
    data = text.encode("utf-8") if isinstance(text, str) else text
    if overwrite and is_special(path):
        write_into(path, data)
        return
    clean_stale_temps(path.parent, path.name)
    if not overwrite and os.path.lexists(path):
        raise FileExistsError(17, "File exists", str(path))
    tmp = temp_path(path)
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if overwrite:
            os.replace(tmp, path)
        else:
            os.link(tmp, path)  # fails if path exists: exclusive, unlike a rename
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
    fsync_dir(path.parent)


def is_special(path: str | Path) -> bool:
    """Whether ``path`` is (or links to) something other than a regular file or a folder: a device such as
    /dev/null, a FIFO, a socket. Writing there means writing into it; a rename over it would replace it (as
    root: /dev/null became a regular file)."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def write_into(path: str | Path, data: bytes) -> None:
    """Write ``data`` into the existing device or FIFO ``path`` (``is_special``), as a shell's ``>`` would; a
    FIFO that no process reads is an ``OSError`` at once, not a wait without end."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    except OSError as err:
        if err.errno == errno.ENXIO:
            raise OSError(errno.ENXIO, "a FIFO that no process reads", str(path)) from None
        raise
    try:
        os.set_blocking(fd, True)
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
    finally:
        os.close(fd)


def clean_stale_temps(folder: str | Path, name: str | None = None) -> list[Path]:
    """Remove temporary files of ``write_atomic`` in ``folder`` whose writer is gone; returns them.

    Only names of the form ``.NAME.<pid>.<hex12>.tmp`` are touched (for the
    target ``name`` only, if given), and only when that process no longer
    exists or the file is older than ``STALE_AGE``: a save in progress in
    another process keeps its temporary file.
    """
    removed: list[Path] = []
    with contextlib.suppress(OSError):
        for entry in os.scandir(folder):
            match = _TEMP.fullmatch(entry.name)
            if match is None or (name is not None and match["name"] != name):
                continue
            with contextlib.suppress(OSError):
                old = time.time() - entry.stat(follow_symlinks=False).st_mtime > STALE_AGE
                if old or not _alive(int(match["pid"])):
                    os.unlink(entry.path)
                    removed.append(Path(entry.path))
    return removed


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def fsync_dir(folder: Path) -> None:
    """Make a rename in ``folder`` durable where the platform allows it."""
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
