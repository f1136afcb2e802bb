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


class SensedProfile(Chunked[ProfileSample]):
    """The ground-profile map (eqs 9-10): an append-only sequence of ``ProfileSample`` in chunks.

    Samples taken in at once (``extend_columns``) are stored as rows (t, x, z, dy, step) and become
    objects when first read, in place (the same object on every read after); ``append`` keeps the
    object it is given. A copy shares the full chunks (they change only where a row becomes its
    sample, which both copies would make alike) and copies the last: O(1) in the length of the walk.
    """

    __slots__ = ()

    def __init__(self, samples: Iterable[ProfileSample] = ()) -> None:
        super().__init__(samples)

    def extend_columns(self, t: list[float], x: list[float], z: list[float], dy: list[float], step: list[bool]) -> None:
        """Append samples given as columns (equal lengths): t [s], x and z [m] absolute, dy [m] of eq (11)."""
        self._put(list(zip(t, x, z, dy, step, strict=True)))

    def _get(self, i: int) -> ProfileSample:
        """Sample i (0 <= i < len), made from its row on the first read."""
        chunk = self._chunks[i // CHUNK]
        k = i % CHUNK
        sample = chunk[k]
        if sample.__class__ is tuple:
            sample = chunk[k] = ProfileSample(*sample)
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
        for chunk in list(self._chunks):
            for k, sample in enumerate(chunk):
                if sample.__class__ is tuple:
                    chunk[k] = ProfileSample(*sample)
            yield from list(chunk) if chunk is self._chunks[-1] else chunk
