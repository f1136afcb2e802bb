"""Error types of meltran_viz: every refusal is a ``MeltranError``."""

from __future__ import annotations


class MeltranError(Exception):
    """Base of every error meltran_viz raises on purpose."""


class TerrainError(MeltranError):
    """A terrain file or terrain description is malformed or unusable.

    The message names the source (file), the field and what was expected.
    """

    def __init__(self, source: str, field: str, expected: str) -> None:
        self.source = source
        self.field = field
        self.expected = expected
        super().__init__(f"{source}: field '{field}': {expected}")


class ParameterError(MeltranError):
    """A parameter has an impossible value or an unknown name."""

    def __init__(self, name: str, problem: str) -> None:
        self.name = name
        self.problem = problem
        super().__init__(f"parameter '{name}': {problem}")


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
