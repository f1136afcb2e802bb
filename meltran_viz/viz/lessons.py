"""Lessons: a terrain, parameters and the key moments of its walk, each with a short explanation.

A lesson loads its preset and parameters, the walk is simulated, and its key
moments are found in the walk log (the first stepping decision, the safe stop,
the first landing on a raised tread, each new transition of Fig 10, the end),
never at fixed times. The page plays to each moment and pauses there with the
explanation (Next / Back). No viser here: the session drives the page.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..log import Foothold, WalkLog
from ..params import WalkParams


@dataclass(frozen=True)
class Moment:
    """A time of the walk worth pausing at, and what to see there."""

    t: float  # [s]
    text: str


@dataclass(frozen=True)
class Ending:
    """How the simulated walk ended (``Walker.outcome`` and ``reason``)."""

    outcome: str
    reason: str
    t: float  # [s] end of the walk


Finder = Callable[[WalkLog, Ending], list[Moment]]


@dataclass(frozen=True)
class Lesson:
    key: str
    title: str
    terrain: str  # preset name in terrains/
    intro: str
    find: Finder
    params: dict[str, object] = field(default_factory=dict)  # WalkParams fields changed from the defaults
    short: str = ""  # the button's label (the title when empty)

    def walk_params(self) -> WalkParams:
        return WalkParams().replace(**self.params)


def _landed(log: WalkLog, f: Foothold) -> float:
    """[s] the first logged frame of the support phase that foothold ``f`` begins: paused there, the status
    readout and Fig 10 show f's pattern (the frame at the landing instant still belongs to the phase before)."""
    return next((fr.t for fr in log.frames if fr.phase >= f.index and fr.t >= f.t), f.t)


def _end(e: Ending, text: str) -> Moment:
    return Moment(e.t, f"The walk ends: {e.outcome} — {e.reason}. {text}")


def _stepping(log: WalkLog, e: Ending) -> list[Moment]:
    out: list[Moment] = []
    first = next((d for d in log.decisions if d.kind == "stepping"), None)
    if first is not None:
        out.append(Moment(first.t, (
            f"Support {first.phase}: {first.reason}. With Table 2's step lengths the raised treads leave too "
            "little landing area after eq (12)'s margins, so the planner takes the stepping gait of §6.3, steps "
            "(2)'–(5)': one step forward to P1, where pattern III turns the body back, and one step back to P2."
        )))  # fmt: skip
        back = next((d for d in log.decisions if d.kind == "step_back" and d.t > first.t), None)
        if back is not None:
            out.append(Moment(back.t, (
                f"The committed step back to P2 = {back.p1 or 0:.3f} m (§6.3 (5)′): from there the robot starts "
                "again with pattern I, now close enough to place its feet on the tread."
            )))  # fmt: skip
    raised = next((f for f in log.footholds if f.z > 0.005), None)
    if raised is not None:
        out.append(Moment(_landed(log, raised), (
            f"Foothold {raised.index} lands on the raised tread at x = {raised.x:.3f} m, z = {100 * raised.z:.1f} cm: "
            "the stepping gait made it reachable."
        )))  # fmt: skip
    return [*out, _end(e, "The paper's robot needed the stepping gait twice on these stairs (§7).")]


def _safe_stop(log: WalkLog, e: Ending) -> list[Moment]:
    out: list[Moment] = []
    stepping = [d for d in log.decisions if d.kind == "stepping"]
    if stepping:
        out.append(Moment(stepping[0].t, (
            "The ditch is in the landing-area map as a gap wider than s_max (eq 12 keeps d away from its edges), "
            "so no foothold two steps ahead exists: §6.1's safe-walking condition forbids walking on, and the "
            f"planner takes the stepping gait of §6.3 (2)'–(5)' ({stepping[0].reason}). Each one moves P2 up to "
            "s_step nearer the ditch."
        )))  # fmt: skip
    stuck = next((b for a, b in zip(stepping, stepping[1:], strict=False) if b.p2 == a.p2), None)
    if stuck is not None and stuck.p1 is not None:
        out.append(Moment(stuck.t, (
            f"Support {stuck.phase}: the same stepping gait again (P1 = {stuck.p1:.3f} m, back to P2 = "
            f"{stuck.p2 or 0:.3f} m): P1 is the last landable point before the ditch's inhibited area (eq 12), so "
            "stepping gains no more ground; the robot is marking time (§6.3: I → III → I → III)."
        )))  # fmt: skip
    stop = next((d for d in log.decisions if d.kind in ("stop", "rest")), None)
    if stop is not None:
        why = (
            "The walk's marking-time rule (max_stepping_cycles stepping gaits in a row that gain no ground) ends "
            "it: the robot rests on both feet on P2"
            if stop.reason.startswith("marking time")
            else "No two-step plan and no stepping gait: §6.1's safe stop, a last step and rest"
        )
        out.append(Moment(stop.t, f"{stop.reason}. {why}, and never steps into the ditch (§6.1)."))
    return [*out, _end(e, "Stopping is a success of the planner: it never steps on ground it has not seen to be safe.")]


def _pitch_off(log: WalkLog, e: Ending) -> list[Moment]:
    out: list[Moment] = []
    seen = next((s for s in log.profile if s.step), None)
    if seen is not None:
        out.append(Moment(seen.t, (
            f"The sensor sees the first step at x = {seen.x:.3f} m. The body pitches by about ±1° (§5.1), which "
            "tilts the beam; eqs (7)–(8) correct the detection point and height with the pitch angle. Here the "
            "correction is switched off, so the sensed heights and positions are off by S_x·sin θ."
        )))  # fmt: skip
    fall = next((d for d in log.decisions if d.kind == "fall"), None)
    t_fall = fall.t if fall is not None else e.t
    out.append(Moment(t_fall, (
        f"{e.outcome}: {e.reason}. The robot trusted heights measured through a tilted beam and misjudged the "
        "stairs. Restore the correction (Params: eqs 7-8 correction) and the same walk reaches the goal."
    )))  # fmt: skip
    return out


_FIG10 = {
    ("I", "II"): "I → II (s2 > 0): from a standstill ahead of the foot to walking forward over it",
    ("II", "II"): "II → II (s2 > 0): walking on, the CoM passing over each foot",
    ("II", "III"): "II → III (s2 < 0): the next step goes back, so the body turns behind the new foot",
    ("III", "I"): "III → I (s2 > 0): after the step back the body turns ahead of the foot again",
    ("III", "IV"): "III → IV (s2 < 0): backward walking, the CoM passing backward over the foot",
    ("IV", "IV"): "IV → IV (s2 < 0): walking backward on",
    ("IV", "I"): "IV → I (s2 > 0): backward walking turns forward again",
    ("I", "III"): "I → III (s2 < 0): from ahead of the foot straight to turning behind the next one",
}


def _transitions(log: WalkLog, e: Ending) -> list[Moment]:
    out: list[Moment] = []
    seen: set[tuple[str, str]] = set()
    footholds = log.footholds
    for before, f in zip(footholds, footholds[1:], strict=False):
        pair = (before.pattern, f.pattern)
        if pair in seen or pair not in _FIG10:
            continue
        seen.add(pair)
        backward = " Backward motion: the CoM moves against the walking direction here." if pair[1] == "III" else ""
        out.append(Moment(_landed(log, f), f"Foothold {f.index}: {_FIG10[pair]} (Fig 10, Table 1).{backward}"))
    missing = [_FIG10[p].split(":")[0] for p in (("III", "IV"), ("IV", "IV"), ("IV", "I")) if p not in seen]
    note = ""
    if missing:
        note = (
            f" Not taken in this walk: {', '.join(missing)}. Pattern IV (x̄ = 0, v̄ < 0) is walking backward; "
            "it follows III when the step after a step back goes back again (s2 < 0), see Fig 10's lower row."
        )
    return [*out, _end(e, f"Fig 10 in the Explain tab lights each transition as it is taken.{note}")]


LESSONS: tuple[Lesson, ...] = (
    Lesson("stepping", "The stepping gait on the paper's stairs", "paper_stairs",
           "Why the robot steps forward and back before climbing (§6.3, §7).", _stepping,
           short="Stepping gait"),
    Lesson("stop", "A safe stop before a ditch too wide to cross", "ditch_stop",
           "§6.1's safe-walking condition: no footholds two steps ahead, no walking on; marking time ends it.",
           _safe_stop,
           short="Safe stop at a ditch"),
    Lesson("pitch", "Body pitch without the eqs 7–8 correction", "paper_stairs",
           "The body pitches by about 1°; without eqs (7)–(8) the sensed stairs are wrong (§5.1).", _pitch_off,
           {"pitch_error": 0.02, "pitch_correction": False}, short="Pitch correction off"),
    Lesson("fig10", "The pattern transitions of Fig 10", "paper_stairs",
           "Patterns I–IV (Table 1) and how the sign of s2 picks the next one (Fig 10, §4).", _transitions,
           short="Fig 10 transitions"),
)  # fmt: skip


def key_moments(lesson: Lesson, log: WalkLog, ending: Ending) -> list[Moment]:
    """The lesson's moments in time order (at least one: the end of the walk)."""
    moments = sorted(lesson.find(log, ending), key=lambda m: m.t)
    return moments or [_end(ending, "")]
