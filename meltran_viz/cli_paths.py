"""Where the command line reads and writes (docs/formats.md §2): ``--out`` and ``--html`` checked before a
walk is simulated (a folder, a missing or unwritable folder, the terrain itself, a device or FIFO), stdout kept
for the result, and the result file ``figures`` reads. A refusal is a ``UsageError`` (exit 2, one line)."""

from __future__ import annotations

import contextlib
import io
import json
import os
import stat
import sys
from collections.abc import Iterator
from pathlib import Path

from .files import MAX_FILE_BYTES, is_special, read_bounded, temp_path
from .terrain_file import FORMAT as TERRAIN_FORMAT


class UsageError(Exception):
    """Bad command-line words (exit 2)."""


def out_path(text: str | None) -> Path | None:
    """Where ``--out`` writes (None: stdout); refused before any work if it cannot be a file."""
    return None if text == "-" else _file_path(text, "--out", "result.json")


def html_path(text: str | None) -> Path | None:
    """Where ``--html`` writes the replay; refused before any work if it cannot be a file."""
    return _file_path(text, "--html", "walk.html")


def _file_path(text: str | None, option: str, example: str) -> Path | None:
    """The file ``option`` names (None when not given), refused if it is a folder, its folder is missing or
    nothing can be written there (tried with a temporary file, so a walk is never simulated only to be lost)."""
    if text is None:
        return None
    path = Path(text)
    if path.is_dir():
        raise UsageError(f"{option}: {path} is a folder; give a file name, e.g. {path / example}")
    if not path.parent.is_dir():
        raise UsageError(f"{option}: folder {path.parent} does not exist")
    if is_special(path):  # /dev/null, a FIFO: written into (--out) as a shell's > would, never replaced
        if option != "--out":
            raise UsageError(f"{option}: {path} is not a regular file; give a file name, e.g. {example}")
        return path
    probe = temp_path(path)
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
        os.unlink(probe)
    except OSError as err:
        raise UsageError(f"{option}: cannot write in folder {path.parent}: {err.strerror or err}") from None
    return path


def _same_file(a: Path, b: Path) -> bool:
    """Whether ``a`` and ``b`` name one file (an existing one, or the same path to be)."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def refuse_overwriting_input(out: Path | None, html: Path | None, terrain: Path) -> None:
    """``--out`` and ``--html`` may replace any file but the terrain walked, any other terrain file, and each
    other (lost work: a terrain written by hand)."""
    for option, path in (("--out", out), ("--html", html)):
        if path is not None and _same_file(path, terrain):
            raise UsageError(f"{option}: {path} is the terrain file; writing there would replace it")
        if path is not None and _is_terrain_file(path):
            raise UsageError(f"{option}: {path} is a terrain file ({TERRAIN_FORMAT}); give the result another name")
    if out is not None and html is not None and _same_file(out, html):
        raise UsageError(f"--out and --html name the same file {out}; give two names")


def _is_terrain_file(path: Path) -> bool:
    """Whether ``path`` is an existing regular file holding a ``meltran-terrain/1`` document."""
    if not path.is_file() or is_special(path):
        return False
    try:
        raw = read_bounded(path, MAX_FILE_BYTES)
        if TERRAIN_FORMAT.encode() not in raw:  # a result or anything else: no JSON parse for it
            return False
        data = json.loads(raw.decode("utf-8-sig"))
    except (OSError, ValueError, RecursionError):  # not JSON, too large, unreadable: not a terrain file
        return False
    return isinstance(data, dict) and data.get("format") == TERRAIN_FORMAT


class ToStderr(io.TextIOBase):
    """``sys.stdout`` while a walk whose result goes to stdout runs: text written to it goes to stderr; a
    planner that closes it closes nothing."""

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        sys.stderr.write(text)
        return len(text)

    def flush(self) -> None:
        sys.stderr.flush()

    def close(self) -> None:
        """Nothing to close: the streams stay open for the result and the summary."""


@contextlib.contextmanager
def stdout_to_stderr() -> Iterator[None]:
    """While the result is due on stdout: whatever else is written there goes to stderr, from Python
    (``print``: ``ToStderr``) and below it (file descriptor 1: ``os.system``, a C library, a child process)."""
    sys.stdout.flush()
    try:
        saved: int | None = os.dup(1)
    except OSError:  # no file descriptor 1 (a GUI's pythonw): Python's own writes are all there is
        saved = None
    if saved is not None:
        try:
            os.dup2(2, 1)
        except OSError:  # no file descriptor 2 (2>&-): leave file descriptor 1 as it is
            os.close(saved)
            saved = None
    try:
        with contextlib.redirect_stdout(ToStderr()):
            yield
    finally:
        if saved is not None:
            os.dup2(saved, 1)
            os.close(saved)


MAX_RESULT_BYTES = 1 << 30  # [bytes] largest result file read (a 600 s walk writes some 15 MB)


def result_file(path: Path) -> Path:
    """``path`` if it is a regular file of at most MAX_RESULT_BYTES: a FIFO or /dev/zero would be read without
    end (a wait or all the memory)."""
    try:
        info = path.stat()
    except OSError as err:
        raise UsageError(f"{path}: cannot read the result file ({err.strerror or err})") from None
    if not stat.S_ISREG(info.st_mode):
        raise UsageError(f"{path}: not a regular file; give a result JSON written by 'meltran-viz walk --out'")
    if info.st_size > MAX_RESULT_BYTES:
        raise UsageError(f"{path}: {info.st_size} bytes, larger than any walk result ({MAX_RESULT_BYTES})")
    return path
