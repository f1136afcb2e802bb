"""Error types of meltran_viz: every refusal is a ``MeltranError``.

Every message is one printable line of bounded length: whatever a user typed
(a key, a name, a value) goes through ``safe_text`` before it is shown, so a
newline or an escape sequence in a file cannot break a terminal or a page.
"""

from __future__ import annotations

MAX_PIECE = 80  # [chars] longest piece of user text a message quotes
MAX_MESSAGE = 400  # [chars] longest message a refusal prints


def safe_text(value: object, limit: int = MAX_PIECE) -> str:
    """``value`` as one printable line of at most ``limit`` characters.

    Control characters (newline, ESC, DEL, C1, Unicode line separators) are
    escaped as ``\\n``, ``\\x1b``, ``\\u2028``; a longer text is cut and says how
    long it was. Never raises (an object whose ``str`` fails shows its type).
    """
    try:
        text = value if isinstance(value, str) else str(value)
    except Exception:  # a hostile __str__, or an int too long to print
        text = f"<{type(value).__name__}>"
    if len(text) > 4 * limit:  # escape only what can be shown
        total, text = len(text), text[: 4 * limit]
    else:
        total = len(text)
    out = "".join(ch if ch.isprintable() or ch == " " else _escape(ch) for ch in text)
    if len(out) > limit or total > len(text):
        keep = max(limit - 24, 8)
        return f"{out[:keep]}... ({total} chars)"
    return out


def _escape(ch: str) -> str:
    code = ord(ch)
    if ch in "\n\r\t":
        return {"\n": "\\n", "\r": "\\r", "\t": "\\t"}[ch]
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def one_line(message: object) -> str:
    """A whole message as one printable line of at most ``MAX_MESSAGE`` characters."""
    return safe_text(message, MAX_MESSAGE)


class MeltranError(Exception):
    """Base of every error meltran_viz raises on purpose."""

    def __str__(self) -> str:
        return one_line(super().__str__())


class TerrainError(MeltranError):
    """A terrain file or terrain description is malformed or unusable.

    The message names the source (file), the field and what was expected.
    """

    def __init__(self, source: str, field: str, expected: str) -> None:
        self.source = source
        self.field = field
        self.expected = expected
        super().__init__(f"{safe_text(source, 160)}: field '{safe_text(field)}': {expected}")


class TerrainExistsError(TerrainError):
    """A new terrain file was to be created, but the name is taken (perhaps by a save a moment ago)."""


class ParameterError(MeltranError):
    """A parameter has an impossible value or an unknown name."""

    def __init__(self, name: str, problem: str) -> None:
        self.name = name
        self.problem = problem
        super().__init__(f"parameter '{safe_text(name)}': {problem}")


class UnreachableError(MeltranError):
    """A leg pose cannot be reached by the planar three-link leg."""


class ExchangeError(MeltranError):
    """A support exchange (eqs 4-5) has no real solution or lies outside the step."""


class ModelError(MeltranError):
    """The robot description (URDF) is missing a frame, a link or a number."""


class PlannerError(MeltranError):
    """A foothold planner could not be loaded, raised, returned something else or took too long (§6).

    The message is one line and names the planner.
    """

    def __init__(self, planner: str, problem: str) -> None:
        self.planner = planner
        self.problem = " ".join(problem.split())  # one line, whatever the planner's own message was
        super().__init__(f"planner '{planner}': {self.problem}")

    def __reduce__(self) -> tuple[type[PlannerError], tuple[str, str]]:
        return (PlannerError, (self.planner, self.problem))  # copy and pickle (checkpoints, process pools)
