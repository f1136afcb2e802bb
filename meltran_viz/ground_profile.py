"""The ground-profile map's samples (§5.1, eqs 9-11): ``ProfileSample`` and the column store ``SensedProfile``.

Samples are kept as columns in chunks, so a copy (the browser's checkpoints)
shares every full chunk and a run of readings taken in at once becomes objects
only when read. Times in [s], positions in world [m].
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any, overload


@dataclass(frozen=True)
class ProfileSample:
    """One sensed point of the ground-profile map, eqs (9)-(10), with eq (11)."""

    t: float  # [s]
    x: float  # [m] absolute (world) x
    z: float  # [m] absolute (world) height
    dy: float  # [m] eq (11) at this sample (0 for the first three)
    step: bool  # |dy| exceeded the threshold: a step was detected here


class SensedProfile(Sequence[ProfileSample]):
    """The ground-profile map (eqs 9-10): an append-only sequence of ``ProfileSample``, kept as columns.

    Samples taken in at once (``extend``) become objects only when read, each once (the same object on
    every read); ``append`` keeps the object it is given. The columns come in chunks of ``CHUNK``
    samples: a copy shares the full ones (they never change but for objects made on reading, which
    both copies would make alike) and copies the last, so it costs O(1) in the length of the walk.
    """

    CHUNK = 256  # [-] samples a chunk holds
    __slots__ = ("_chunks", "_n")

    def __init__(self, samples: Iterable[ProfileSample] = ()) -> None:
        # each chunk: [t [s], x [m], z [m], dy [m], step, the objects (None where not made yet)]
        self._chunks: list[list[list[Any]]] = []
        self._n = 0
        for sample in samples:
            self.append(sample)

    def _last(self) -> list[list[Any]]:
        """The chunk the next sample goes to."""
        if not self._chunks or len(self._chunks[-1][0]) >= self.CHUNK:
            self._chunks.append([[], [], [], [], [], []])
        return self._chunks[-1]

    def append(self, sample: ProfileSample) -> None:
        t, x, z, dy, step, made = self._last()
        t.append(sample.t)
        x.append(sample.x)
        z.append(sample.z)
        dy.append(sample.dy)
        step.append(sample.step)
        made.append(sample)
        self._n += 1

    def extend(self, t: list[float], x: list[float], z: list[float], dy: list[float], step: list[bool]) -> None:
        """Append samples given as columns (equal lengths)."""
        chunk = self._last()
        columns: tuple[list[Any], ...] = (t, x, z, dy, step)
        if len(chunk[0]) + len(t) <= self.CHUNK:  # the run fits in the last chunk (most runs)
            for column, values in zip(chunk, columns, strict=False):
                column.extend(values)
            chunk[5].extend([None] * len(t))
            self._n += len(t)
            return
        i = 0
        while i < len(t):
            chunk = self._last()
            j = min(len(t), i + self.CHUNK - len(chunk[0]))
            for column, values in zip(chunk, columns, strict=False):
                column.extend(values[i:j])
            chunk[5].extend([None] * (j - i))
            self._n += j - i
            i = j

    def _get(self, i: int) -> ProfileSample:
        chunk = self._chunks[i // self.CHUNK]
        k = i % self.CHUNK
        sample = chunk[5][k]
        if sample is None:
            sample = chunk[5][k] = ProfileSample(chunk[0][k], chunk[1][k], chunk[2][k], chunk[3][k], chunk[4][k])
        return sample  # type: ignore[no-any-return]

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, i: int) -> ProfileSample: ...

    @overload
    def __getitem__(self, i: slice) -> list[ProfileSample]: ...

    def __getitem__(self, i: int | slice) -> ProfileSample | list[ProfileSample]:
        if isinstance(i, slice):
            return [self._get(k) for k in range(*i.indices(self._n))]
        if i < 0:
            i += self._n
        if not 0 <= i < self._n:
            raise IndexError("profile index out of range")
        return self._get(i)

    def __iter__(self) -> Iterator[ProfileSample]:
        for c, chunk in enumerate(list(self._chunks)):
            made = chunk[5]
            if None in made:  # make the chunk's objects not made yet (a scan in C when all are)
                for k, sample in enumerate(made):
                    if sample is None:
                        self._get(c * self.CHUNK + k)
            yield from made[: self._n - c * self.CHUNK]

    def __eq__(self, other: object) -> bool:
        if isinstance(other, SensedProfile | list):
            return len(self) == len(other) and list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def copy(self) -> SensedProfile:
        """A copy sharing the full chunks (O(1) in the length of the profile)."""
        twin = SensedProfile()
        twin._chunks, twin._n = list(self._chunks), self._n
        if twin._chunks:
            twin._chunks[-1] = [list(column) for column in twin._chunks[-1]]
        return twin

    def __deepcopy__(self, memo: dict[int, Any]) -> SensedProfile:
        twin = self.copy()
        memo[id(self)] = twin
        return twin
