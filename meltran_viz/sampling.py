"""Between the plant and the recorder: the body's states at the 10 ms sensing instants, in one batch a stretch.

``Sampling`` is a part of ``walk.Walker`` (a mixin). The samples inside a stretch are views of the plant's
trace (``_rows``); the sample of an event's tick, taken after the event (the support may have changed), waits
to be sensed and logged together with the next stretch's samples (``_sample_now``, ``_flush``): nothing reads
the maps in between, so one recorder call a stretch gives the walk the 1 kHz loop gave (tests/test_engine.py).
"""

from __future__ import annotations

import numpy as np

from .log import WalkLog
from .plant import Motion, PitchDeflection, Plant, Trace
from .recorder import Recorder, RowPhase, Rows
from .records import maker
from .robot import MeltranModel
from .support import Support

_new_rows = maker(Rows, positional=True)  # Rows(t, hip, pitch, vx, x_ref, v_ref, u1, q) without the frozen __init__
_new_row_phase = maker(RowPhase)  # RowPhase(...) without the frozen __init__ (records.py)


class Sampling:
    """The walker's samples for the recorder (see the module docstring)."""

    model: MeltranModel
    plant: Plant
    recorder: Recorder
    log: WalkLog
    t: float  # [s]
    done: bool
    reference: bool
    max_tracking_error: float  # [m]
    _motion: Motion
    _pitch: PitchDeflection
    _support: Support
    _pending: Rows | None
    _sense_every: int  # [-] servo ticks a sensing period
    _phase_row: tuple[Support, RowPhase] | None

    def _finish(self, outcome: str, reason: str) -> None:
        raise NotImplementedError  # the event loop's (walk.Walker)

    def _samples(self, trace: Trace, first: int, stop: int) -> tuple[Rows, bool]:
        """The stretch's samples (its trace's ticks first, first + every, ... before ``stop``), after the one
        waiting from the event at its start if there is one (then True)."""
        rows = self._rows(trace, slice(first, stop if stop > 0 else 0, self._sense_every))
        pending = self._pending
        if pending is None:
            return rows, False
        self._pending = None
        return _joined(pending, rows), True

    def _keep_trace(self, trace: Trace, tracking: float | None) -> None:
        """Log the stretch's servo ticks; ``tracking`` [m]: their largest |x_ref - x| (None: measure it)."""
        if len(trace.t):
            if tracking is None:
                err = trace.x_rel if trace.x_ref is None else trace.x_ref - trace.x_rel  # x_ref None: zero
                tracking = float(np.abs(err).max())
            if tracking > self.max_tracking_error:
                self.max_tracking_error = tracking
            self.log.traces.append(trace)

    def _rows(self, tr: Trace, idx: slice) -> Rows:
        """The trace's states at the sample ticks ``idx`` (a slice of the trace: views, no copies) as recorder
        rows."""
        t = tr.t[idx]
        q = tr.q
        if q is None:
            hip = np.empty((len(t), 2))
            self._motion.hips(t, tr.x_rel[idx], out=hip)
            pitch = self._pitch.many(t)
        else:
            q = q[idx]
            hip = np.array([self.model.hip_position(row) for row in q]).reshape(-1, 2)
            pitch = q[:, 2]
        x_ref = tr.x_ref[idx] if tr.x_ref is not None else np.zeros(len(t))
        v_ref = tr.v_ref[idx] if tr.v_ref is not None else np.zeros(len(t))
        return _new_rows(t, hip, pitch, tr.vx[idx], x_ref, v_ref, tr.u1[idx], q)

    def _sample_now(self, defer: bool = True) -> None:
        """The sample of the current tick, after its events (the support may have changed).

        Unless the walk ended (or runs as the reference), it waits to be sensed and logged together with
        the samples of the next stretch (``_pending``): nothing reads the maps in between (the plant does not,
        the next events come after that stretch's samples), and ``_run`` logs it before it returns.
        """
        s = self.plant.state()
        hip = s.hip if s.q is not None else self._motion.hip(s.t, s.x_rel)
        one = np.array
        q_sim = None if s.q is None else one([s.q])
        rows = Rows(
            one([self.t]), one([hip]), one([s.pitch]), one([s.vx]), one([s.x_ref]), one([s.v_ref]), one([s.u1]), q_sim
        )
        if defer and not self.done and not self.reference:
            self._pending = rows
            return
        _, problem = self.recorder.record(self._motion, self._row_phase(), rows, self.done)
        if problem:
            self._finish("fell", problem)

    def _flush(self) -> None:
        """Sense and log the sample waiting for the next stretch (the caller reads the walk now)."""
        rows, self._pending = self._pending, None
        if rows is not None:
            _, problem = self.recorder.record(self._motion, self._row_phase(), rows, False)
            if problem:
                self._finish("fell", problem)

    def _row_phase(self) -> RowPhase:
        """What the log needs of the support phase (made once per phase)."""
        sp, made = self._support, self._phase_row
        if made is None or made[0] is not sp:
            row = _new_row_phase(index=sp.index, pattern=sp.pattern.value, foot=sp.foot, believed=(sp.x, sp.z))
            made = self._phase_row = (sp, row)
        return made[1]


def _joined(a: Rows, b: Rows) -> Rows:
    """The rows of ``a`` then those of ``b``."""
    if not len(b):
        return a
    q = None if a.q is None or b.q is None else np.concatenate((a.q, b.q))
    cat = np.concatenate
    return Rows(cat((a.t, b.t)), cat((a.hip, b.hip)), cat((a.pitch, b.pitch)), cat((a.vx, b.vx)),
                cat((a.x_ref, b.x_ref)), cat((a.v_ref, b.v_ref)), cat((a.u1, b.u1)), q)  # fmt: skip
