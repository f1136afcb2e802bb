"""Foothold planners you can bring: the View a planner sees, the Plan it returns, and the referee (docs/formats.md §6).

A planner is a plain callable ``plan(view) -> Plan``, called at mid-stance of
each support phase (or at its turning point, patterns I/III), the instant §6.3
chooses P1 and P2. The ``View`` holds only what the robot knows then: its
foothold, the landing-area map M (§5.2), the heights the sensor measured, the
parameters and the goal. It never holds the true terrain.

The simulator stays the referee: ``referee`` checks every plan before it is
carried out (finite numbers, step lengths in [s_min, s_max], step heights
within max_step_height, the support exchange of eqs 4-6 into the pattern
Fig 10 gives, P2 behind P1 for a stepping gait, ``goal`` only at or past the
goal). ``safe_stop`` is what the walker does instead of a refused plan.
"""

from __future__ import annotations

import copy
import ctypes
import dataclasses
import functools
import math
import numbers
import os
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .errors import MAX_MESSAGE, ExchangeError, PlannerError, safe_text
from .intervals import IntervalSet
from .lipm import Exchange, Pattern, next_pattern, pattern_parameters, support_exchange
from .params import WalkParams
from .planner_loading import BUILTINS, load_planner

Interval = tuple[float, float]  # [start, end] in [m]
KINDS = ("walk", "stepping", "stop", "goal", "rest")
STEP_TOLERANCE = 1e-6  # [m] step lengths may exceed [s_min, s_max] by this much (rounding)
HEIGHT_SLACK = 0.004  # [m] sensed step heights may exceed max_step_height by this much (sensing error)


@dataclass(frozen=True)
class View:
    """What the robot knows at a planning instant (§6.3): nothing the sensor has not seen. Positions world [m]."""

    x: float  # [m] current foothold P
    z: float  # [m] its height, as the robot believes it (dead reckoning, eqs 9-10)
    pattern: str  # "I".."IV": the pattern of the current support phase (Table 1)
    landing: tuple[Interval, ...]  # M, sorted disjoint (a, b) intervals [m] (§5.2)
    height_at: Callable[[float], float | None]  # sensed height [m] at x [m], None where nothing was scanned
    params: WalkParams  # the parameters in force (s_min, s_max, s_d, s_step, max_step_height, ...)
    goal: float  # [m] the walk succeeds once a foothold reaches x >= goal and the robot rests
    turning: bool  # the CoM turns on this foot (patterns I/III): the robot may rest here
    stepping_in_row: int  # stepping gaits in a row that gained no ground
    frontier: float  # [m] the farthest x the sensor has scanned so far
    inhibited: tuple[Interval, ...] = ()  # landing-inhibited areas of eq (12) [m]
    t: float = 0.0  # [s] simulated time of the planning instant
    index: int = 0  # index of the current foothold (P0 = 0)
    landing_map: IntervalSet | None = dataclasses.field(default=None, repr=False, compare=False)  # M, if at hand

    @property
    def m(self) -> IntervalSet:
        """M as an ``IntervalSet`` (intersection, reachable areas, closest points): ``landing_map`` when the
        walker handed over its own (no copy: O(1) in the length of the walk), else built from ``landing``."""
        return self.landing_map if self.landing_map is not None else IntervalSet(self.landing)


@dataclass(frozen=True)
class Plan:
    """What a planner asks for (docs/formats.md §6).

    ``kind``: ``walk`` (P1 then P2 ahead), ``stepping`` (P1 ahead, P2 behind
    it: Fig 8), ``stop`` (a last step to P1, then rest), ``goal`` (a last step
    to P1 at or past the goal), ``rest`` (stay on the current foothold; only a
    CoM turning on it, I/III, can stop there). ``s1``, ``s2`` are optional: the
    landing areas the planner considered, drawn in the browser.
    """

    kind: str
    p1: float | None = None  # [m]
    p2: float | None = None  # [m]
    reason: str = ""
    s1: tuple[Interval, ...] = ()
    s2: tuple[Interval, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Plan.kind must be one of {', '.join(KINDS)}; got {self.kind!r}")
        if not isinstance(self.reason, str):
            raise ValueError(f"Plan.reason must be a str (one line for people), got {type(self.reason).__name__}")


Planner = Callable[[View], Plan]


def call_planner(planner: Planner, name: str, view: View, time_limit: float) -> Plan:
    """``planner(view)`` in a worker thread, at most ``time_limit`` [s] of its CPU time.

    Raises ``PlannerError`` when it raises, returns anything but a ``Plan`` or
    takes longer: ``time_limit`` of the worker thread's CPU time, or ``WAIT_FACTOR``
    times it of wall time for a planner that waits instead of computing. A planner
    out of time is stopped (``_Worker.stop``): it cannot freeze the simulator or a
    browser tab, nor keep a core once the walk gave up on it. CPU time, so that a
    busy machine that leaves a quick planner without a core for a moment does not
    end the walk. The worker threads are kept for the next calls (``_Worker``):
    starting a thread per call cost about as much as a step's planning. The
    built-in planners run in the caller's thread (``_runs_inline``).
    """
    if _runs_inline(planner):
        return _call_inline(planner, name, view, time_limit)
    box: dict[str, Any] = {}
    done = threading.Event()
    worker = _Worker.take()
    worker.run(planner, _private(view), box, done)
    if not done.wait(time_limit) and not _finishes(worker, box, done, time_limit):
        worker.stop(box)
        raise _too_long(name, view, time_limit)
    if "error" in box:
        err = box["error"]
        raise PlannerError(name, f"raised {type(err).__name__}: {err}")
    return _checked(box.get("plan"), name)


def _private(view: View) -> View:
    """A copy of ``view`` for a planner of one's own: what it writes into it (``object.__setattr__`` on the
    frozen fields, on ``params``, on M's set) leaves the referee's view (its safe stop reads M) and the walker's
    parameters as they were. O(1): the other fields are immutable values, shared."""
    mine = copy.copy(view)
    object.__setattr__(mine, "params", copy.copy(view.params))
    if view.landing_map is not None:  # the same intervals (a tuple) in a set of its own
        object.__setattr__(mine, "landing_map", IntervalSet._normalised(view.landing_map.intervals))
    return mine


WAIT_FACTOR = 10.0  # a planner call may wait (not compute) this many times planner_time_limit of wall time
_INLINE = frozenset(BUILTINS.values())  # "module:name" of the planners that run in the caller's thread


@functools.lru_cache(maxsize=64)
def _runs_inline(planner: Planner) -> bool:
    """A built-in planner (``BUILTINS``) runs in the caller's thread: it only computes on the view (never
    waits, never loops without end: each pass of ``paper`` leaves one interval of M out), so it always
    returns, and the limit can be checked when it does with the same verdict a worker thread would give."""
    return f"{getattr(planner, '__module__', '')}:{getattr(planner, '__qualname__', '')}" in _INLINE


def _call_inline(planner: Planner, name: str, view: View, time_limit: float) -> Plan:
    """``planner(view)`` in this thread, held to the limits of ``call_planner`` once it returned: at least
    ``time_limit`` [s] of this thread's CPU time, or ``WAIT_FACTOR`` times it of wall time, is too long.
    (The hand-off to a worker thread cost a built-in planner's call as much CPU as the planning.)"""
    cpu, wall = time.thread_time(), time.monotonic()
    try:
        plan = planner(view)
    except Exception as err:  # noqa: BLE001 - reported as a worker's error would be
        raise PlannerError(name, f"raised {type(err).__name__}: {err}") from None
    waited = time.monotonic() - wall  # [s] a thread's CPU time never exceeds the time that passed: ask for it
    if waited >= time_limit and (time.thread_time() - cpu >= time_limit or waited >= WAIT_FACTOR * time_limit):
        raise _too_long(name, view, time_limit)  # only when that much has passed (a system call)
    return _checked(plan, name)


def _too_long(name: str, view: View, time_limit: float) -> PlannerError:
    return PlannerError(
        name,
        f"took longer than planner_time_limit = {time_limit:g} s (of CPU time, or {WAIT_FACTOR * time_limit:g} s"
        f" of waiting) at x={view.x:.3f} m",
    )


def _checked(plan: object, name: str) -> Plan:
    """``plan`` if it is a ``Plan``, its reason made one printable line of at most MAX_MESSAGE characters (the
    result's reasons are one line for people, docs/formats.md §2); else ``PlannerError``."""
    if not isinstance(plan, Plan):
        raise PlannerError(name, f"returned {type(plan).__name__}, not a meltran_viz.planning.Plan")
    if type(plan) is not Plan or not _plain_areas(plan.s1) or not _plain_areas(plan.s2):
        plan = _plain(plan, name)  # a subclass (fields that change as they are read) or odd s1/s2: a plain copy
    if len(plan.reason) > MAX_MESSAGE or not plan.reason.isprintable():
        return dataclasses.replace(plan, reason=safe_text(plan.reason, MAX_MESSAGE))
    return plan


MAX_AREAS = 10_000  # [-] most intervals a plan's s1 or s2 may carry (they are only drawn)


def _plain_areas(value: object) -> bool:
    """Whether ``value`` is a tuple of finite (a, b) float pairs with a <= b already (the built-ins' s1, s2)."""
    return type(value) is tuple and all(
        type(i) is tuple and len(i) == 2 and type(i[0]) is float and type(i[1]) is float and -1e9 < i[0] <= i[1] < 1e9
        for i in value
    )


def _areas(value: object) -> tuple[Interval, ...]:
    """A plan's s1 or s2 as at most MAX_AREAS finite (a, b) pairs with a <= b; anything else: none (they are
    drawn, never used to walk)."""
    try:
        areas = tuple((float(a), float(b)) for a, b in value)  # type: ignore[attr-defined]
    except Exception:  # noqa: BLE001 - a planner's junk: draw nothing
        return ()
    ok = len(areas) <= MAX_AREAS and all(math.isfinite(a) and math.isfinite(b) and a <= b for a, b in areas)
    return areas if ok else ()


def _plain(plan: Plan, name: str) -> Plan:
    """A plain ``Plan`` with each field of ``plan`` read once; ``PlannerError`` if they cannot be read."""
    try:
        fields = (plan.kind, plan.p1, plan.p2, plan.reason, plan.s1, plan.s2)
        return Plan(fields[0], fields[1], fields[2], fields[3], _areas(fields[4]), _areas(fields[5]))
    except Exception as err:  # noqa: BLE001 - whatever the planner's own class does
        raise PlannerError(name, f"returned a Plan whose fields cannot be read: {type(err).__name__}: {err}") from None


def _finishes(worker: _Worker, box: dict[str, Any], done: threading.Event, time_limit: float) -> bool:
    """Whether a call already ``time_limit`` [s] of wall time old ends before its CPU time or waiting runs out."""
    deadline = time.monotonic() + (WAIT_FACTOR - 1.0) * time_limit
    poll = min(max(time_limit / 10.0, 1e-3), 0.05)  # [s]
    while not done.wait(poll):
        if worker.cpu_time(box) >= time_limit or time.monotonic() >= deadline:
            return done.is_set()
    return True


class PlannerStopped(BaseException):  # noqa: N818 - not an error of the planner's: the walk gave up on it
    """Raised inside a planner of one's own that ran out of time (``_Worker.stop``), as ``KeyboardInterrupt``
    would be: a ``BaseException``, so that the planner's own ``except Exception`` does not keep it going."""


def _async_raise(ident: int, exc: type[BaseException] | None) -> None:
    """Have the thread ``ident`` raise ``exc`` at its next Python instruction (None: cancel one not yet raised).

    CPython's ``PyThreadState_SetAsyncExc``, the one way to stop a Python thread from outside (a thread blocked
    in a system call, a ``sleep`` or a socket, raises when that returns; nothing happens where ctypes cannot
    reach the C API)."""
    api = getattr(ctypes, "pythonapi", None)
    if api is not None:
        api.PyThreadState_SetAsyncExc(
            ctypes.c_ulong(ident), ctypes.py_object() if exc is None else ctypes.py_object(exc)
        )


class _Worker:
    """A daemon thread that runs planners one after another; idle ones wait in ``_IDLE`` for the next call.

    A worker goes back to ``_IDLE`` once its planner returned (before the caller is told), so callers in
    several threads (browser sessions) each get their own. One whose planner ran out of time is stopped
    (``stop``): its thread ends instead of computing on for a walk that gave up on it.
    """

    _IDLE: list[_Worker] = []
    _LOCK = threading.Lock()

    def __init__(self) -> None:
        self._jobs: list[tuple[Planner, View, dict[str, Any], threading.Event]] = []
        self._ready = threading.Condition(threading.Lock())
        self._state = threading.Lock()  # guards ``_running``: a stop is raised only inside the call it is for
        self._running: dict[str, Any] | None = None  # the box of the call the planner is in, if any
        self._thread = threading.Thread(target=self._serve, name="planner", daemon=True)
        self._thread.start()

    def cpu_time(self, box: dict[str, Any]) -> float:
        """[s] CPU time the worker thread spent on the call of ``box`` so far (0 where the OS cannot say)."""
        start, ident = box.get("cpu0"), self._thread.ident
        if start is None or ident is None or not hasattr(time, "pthread_getcpuclockid"):
            return 0.0
        try:
            return time.clock_gettime(time.pthread_getcpuclockid(ident)) - float(start)
        except OSError:  # the thread ended meanwhile
            return 0.0

    @classmethod
    def take(cls) -> _Worker:
        with cls._LOCK:
            return cls._IDLE.pop() if cls._IDLE else cls()

    def run(self, planner: Planner, view: View, box: dict[str, Any], done: threading.Event) -> None:
        with self._ready:
            self._jobs.append((planner, view, box, done))
            self._ready.notify()

    def stop(self, box: dict[str, Any]) -> None:
        """The caller gave up on the call of ``box``: if the planner is still in it, it raises ``PlannerStopped``
        and this worker's thread ends (it is never idle again). A call that already returned is left alone."""
        with self._state:
            if self._running is box and self._thread.ident is not None:
                _async_raise(self._thread.ident, PlannerStopped)

    def _serve(self) -> None:
        try:
            while True:
                with self._ready:
                    while not self._jobs:
                        self._ready.wait()
                    planner, view, box, done = self._jobs.pop()
                with self._state:
                    self._running = box
                box["cpu0"] = time.thread_time()
                try:
                    box["plan"] = planner(view)
                except PlannerStopped:
                    raise
                except BaseException as err:  # noqa: BLE001 - whatever the user's code raises is reported
                    box["error"] = err
                del planner, view  # hold nothing of the walk while idle
                with self._state:  # from here on no stop is raised: one asked for as the planner returned is void
                    self._running = None
                    _async_raise(threading.get_ident(), None)
                with _Worker._LOCK:
                    _Worker._IDLE.append(self)
                done.set()
        except PlannerStopped:  # (raised in the planner, or just after it returned): the caller left already
            return

    @classmethod
    def forget_all(cls) -> None:
        """In a forked child: the parent's threads do not exist there."""
        cls._IDLE, cls._LOCK = [], threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_Worker.forget_all)


def _is_number(value: object) -> bool:
    """A finite real number (numpy's too), not a bool; never raises (an int of 400 digits, a float() that
    raises: not a number)."""
    if type(value) is float:  # the common case, without the numbers.Real ABC check
        return math.isfinite(value)
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(float(value))
    except Exception:  # noqa: BLE001 - OverflowError, or whatever a planner's own number class raises
        return False


def _shown(value: object) -> str:
    """A planner's P1 or P2 as a message shows it: its repr, at most 40 characters, never raising."""
    try:
        return safe_text(repr(value), 40)
    except Exception:  # noqa: BLE001 - an int too long to print, a repr that raises
        return f"<{type(value).__name__}>"


def as_floats(plan: Plan) -> Plan:
    """``plan`` with P1 and P2 as plain floats (a planner may return numpy numbers)."""
    if type(plan.p1) in _PLAIN and type(plan.p2) in _PLAIN:
        return plan
    p1 = None if plan.p1 is None else float(plan.p1)
    p2 = None if plan.p2 is None else float(plan.p2)
    return dataclasses.replace(plan, p1=p1, p2=p2)


_PLAIN = (float, type(None))


def _step_problem(label: str, s: float, p: WalkParams) -> str:
    if p.s_min - STEP_TOLERANCE <= s <= p.s_max + STEP_TOLERANCE:
        return ""
    shown = f"{s:.3f}" if abs(s) < 1e3 else f"{s:.3g}"  # 1e300 in 6 characters, not 300 digits
    return f"{label} step {shown} m is outside [s_min, s_max] = [{p.s_min:g}, {p.s_max:g}] m"


def _height_problem(label: str, x: float, z_from: float, view: View) -> str:
    z = view.height_at(x)
    limit = view.params.max_step_height
    if z is None or abs(z - z_from) <= limit + HEIGHT_SLACK:
        return ""  # unsensed ground: the physics (the landing check) decides
    return f"{label} at x={x:.3f} m is {abs(z - z_from) * 100:.1f} cm up or down, more than max_step_height"


@functools.lru_cache(maxsize=8)
def exchange(x_bar_1: float, v_bar_1: float, x_bar_2: float, v_bar_2: float, s: float, t_c: float) -> Exchange:
    """``lipm.support_exchange`` (eqs 4-6), remembered for the few last arguments: the referee checks the
    exchange a plan needs, then the walker carries out the same one (an impossible one raises every time)."""
    return support_exchange(x_bar_1, v_bar_1, x_bar_2, v_bar_2, s, t_c)


def _exchange_problem(view: View, orbit: tuple[float, float], plan: Plan) -> str:
    """The exchanges of eqs (4)-(6) into the patterns of Fig 10 must exist: onto P1 (and P2 when committed)."""
    p = view.params
    pattern = _PATTERNS.get(view.pattern) or Pattern(view.pattern)
    pattern1 = next_pattern(pattern, s2_forward=plan.kind == "walk")
    xb1, vb1 = pattern_parameters(pattern1, p.v_bar, p.x_turn)
    assert plan.p1 is not None
    try:
        exchange(orbit[0], orbit[1], xb1, vb1, plan.p1 - view.x, p.t_c)
    except ExchangeError as err:
        return f"no support exchange onto P1 = {plan.p1:.3f} m with pattern {pattern1.value}: {err}"
    if plan.kind == "stepping":
        assert plan.p2 is not None
        xb2, vb2 = pattern_parameters(next_pattern(pattern1, s2_forward=True), p.v_bar, p.x_turn)
        try:
            exchange(xb1, vb1, xb2, vb2, plan.p2 - plan.p1, p.t_c)
        except ExchangeError as err:
            return f"no support exchange back onto P2 = {plan.p2:.3f} m: {err}"
    return ""


_PATTERNS = {pattern.value: pattern for pattern in Pattern}  # "I".."IV" -> Pattern (a View's pattern)


def referee(plan: Plan, view: View, orbit: tuple[float, float]) -> str:
    """Why ``plan`` cannot be carried out from ``view`` ('' if it can); ``orbit`` is the current (x_bar, v_bar).

    A ``rest`` is never refused here: resting while the CoM passes over the
    foot (II/IV) is physically a fall, and the walker lets it happen. The checks run in a fixed order and
    the first problem found is the answer (the later checks are not needed then).
    """
    p, p1, p2, kind = view.params, plan.p1, plan.p2, plan.kind
    for label, value in (("P1", p1), ("P2", p2)):
        if value is not None and not _is_number(value):
            return f"{label} = {_shown(value)} is not a finite number [m]"
    if kind == "rest":
        return ""
    if p1 is None:
        return f"a '{kind}' plan needs P1"
    if kind in ("walk", "stepping") and p2 is None:
        return f"a '{kind}' plan needs P2"
    problem = _step_problem("P1", p1 - view.x, p) or _height_problem("P1", p1, view.z, view)
    if problem:
        return problem
    if kind == "walk":
        assert p2 is not None
        problem = _step_problem("P1 to P2", p2 - p1, p)
    elif kind == "stepping":
        assert p2 is not None
        z1 = view.height_at(p1)
        problem = _step_problem("P2 behind P1: the", p1 - p2, p) or _height_problem(
            "P2", p2, view.z if z1 is None else z1, view
        )
    elif kind == "goal" and p1 < view.goal - STEP_TOLERANCE:
        problem = f"'goal' but P1 = {p1:.3f} m is short of the goal at {view.goal:.3f} m"
    return problem or _exchange_problem(view, orbit, plan)


def safe_stop(view: View, why: str) -> Plan | None:
    """The safe stop of §6.1 in place of a refused plan: rest at a turning point, else a last step into S1.

    The last step goes to the point of S1 (M one step ahead, within the step
    height limit) closest to P + s_d. None when there is none: the robot falls.
    """
    p = view.params
    if view.turning:
        return Plan("rest", reason=f"{why}: the referee stops the walk here at x={view.x:.3f} m")
    s1 = view.m & IntervalSet.of(view.x + p.s_min, view.x + p.s_max)
    while s1:
        last = s1.closest(view.x + p.s_d)
        assert last is not None
        if not _height_problem("P1", last, view.z, view):
            return Plan("stop", last, None, f"{why}: the referee stops the walk with a last step to {last:.3f} m")
        s1 = IntervalSet(i for i in s1 if not i[0] <= last <= i[1])
    return None


__all__ = [
    "BUILTINS",
    "KINDS",
    "Plan",
    "Planner",
    "View",
    "as_floats",
    "call_planner",
    "load_planner",
    "referee",
    "safe_stop",
]
