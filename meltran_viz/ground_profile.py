"""The ground-profile map's samples (§5.1, eqs 9-11): ``ProfileSample`` and their store ``SensedProfile``.

The samples are kept in chunks (``chunked.Chunked``), so a copy (the browser's
checkpoints) shares every full chunk, and a run of readings taken in at once
becomes objects only when read. Times in [s], positions in world [m].
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import overload

from .chunked import CHUNK, Chunked


@dataclass(frozen=True)
class ProfileSample:
    """One sensed point of the ground-profile map, eqs (9)-(10), with eq (11)."""

    t: float  # [s]
    x: float  # [m] absolute (world) x
    z: float  # [m] absolute (world) height
    dy: float  # [m] eq (11) at this sample (0 for the first three)
    step: bool  # |dy| exceeded the threshold: a step was detected here


class _Rows:
    """Samples taken in at once (``SensedProfile.extend_columns``) as their columns: row r is the profile's
    sample ``start + r``. Never changed once made (copies of the profile share it)."""

    __slots__ = ("start", "t", "x", "z", "dy", "step")

    def __init__(
        self, start: int, t: list[float], x: list[float], z: list[float], dy: list[float], step: list[bool]
    ) -> None:
        self.start, self.t, self.x, self.z, self.dy, self.step = start, t, x, z, dy, step

    def sample(self, i: int) -> ProfileSample:
        """The profile's sample i (a row of these columns)."""
        r = i - self.start
        return ProfileSample(self.t[r], self.x[r], self.z[r], self.dy[r], self.step[r])


class SensedProfile(Chunked[ProfileSample]):
    """The ground-profile map (eqs 9-10): an append-only sequence of ``ProfileSample`` in chunks.

    Samples taken in at once (``extend_columns``) are stored as columns (one record for the run, each of
    its slots pointing to it) and become objects when first read, in place (the same object on every read
    after); ``append`` keeps the object it is given. A copy shares the full chunks (they change only where
    a row becomes its sample, which both copies would make alike) and copies the last: O(1) in the length
    of the walk.
    """

    __slots__ = ()

    def __init__(self, samples: Iterable[ProfileSample] = ()) -> None:
        super().__init__(samples)

    def extend_columns(self, t: list[float], x: list[float], z: list[float], dy: list[float], step: list[bool]) -> None:
        """Append samples given as columns (equal lengths): t [s], x and z [m] absolute, dy [m] of eq (11).
        The lists become the profile's: the caller must not change them after."""
        if not len(t) == len(x) == len(z) == len(dy) == len(step):
            raise ValueError("extend_columns needs columns of equal lengths")
        rows = _Rows(self._n, t, x, z, dy, step)
        self._put_repeated(rows, len(t))

    def _get(self, i: int) -> ProfileSample:
        """Sample i (0 <= i < len), made from its row on the first read."""
        chunk = self._chunks[i // CHUNK]
        k = i % CHUNK
        sample = chunk[k]
        if sample.__class__ is _Rows:
            sample = chunk[k] = sample.sample(i)
        return sample  # type: ignore[no-any-return]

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
            for k, sample in enumerate(chunk):
                if sample.__class__ is _Rows:
                    chunk[k] = sample.sample(c * CHUNK + k)
            yield from list(chunk) if chunk is self._chunks[-1] else chunk
