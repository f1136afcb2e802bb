"""An append-only list kept in chunks, so that a copy shares every full chunk: O(1) in its length.

The walk's log only ever appends records (all immutable), and the browser
copies the whole walker for its checkpoints every half second of simulated
time. ``Chunked`` reads like a list (index, slice, iterate, compare) and
appends like one; a copy shares the full chunks and copies the last.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Any, Generic, TypeVar, overload

from . import native

T = TypeVar("T")
_K = native.load("maps")  # ``_put_repeated`` in C (meltran_viz/_c/maps.c), or None

CHUNK = 256  # [-] records a chunk holds (here, in the sensed profile and in the map's sorted points)


class Chunked(Sequence[T], Generic[T]):
    """A list of records that grows at its end only; ``copy`` (and ``copy.deepcopy``) shares the full chunks.

    The records must be immutable: a copy and the original read the same objects.
    """

    __slots__ = ("_chunks", "_n")

    def __init__(self, items: Iterable[T] = ()) -> None:
        self._chunks: list[list[Any]] = []  # the records (a subclass may keep a raw form it makes them from)
        self._n = 0
        self.extend(items)

    def append(self, item: T) -> None:
        chunks = self._chunks
        if not chunks or len(chunks[-1]) >= CHUNK:
            chunks.append([])
        chunks[-1].append(item)
        self._n += 1

    def extend(self, items: Iterable[T]) -> None:
        """Append each of ``items`` (a chunk at a time: one list extend per chunk they reach)."""
        self._put(list(items))

    def _put(self, items: list[Any]) -> None:
        """Append the stored forms ``items`` (the records themselves here), one list extend per chunk."""
        chunks = self._chunks
        if chunks and len(chunks[-1]) + len(items) <= CHUNK:  # they fit in the last chunk (most runs)
            chunks[-1].extend(items)
            self._n += len(items)
            return
        i = 0
        while i < len(items):
            if not chunks or len(chunks[-1]) >= CHUNK:
                chunks.append([])
            last = chunks[-1]
            j = min(len(items), i + CHUNK - len(last))
            last.extend(items[i:j])
            i = j
        self._n += len(items)

    def _put_repeated(self, item: Any, n: int) -> None:
        """``_put([item] * n)``: one stored form in n slots (a run's record), in C where built (``maps.c``)."""
        if _K is None or self._chunks.__class__ is not list:
            self._put([item] * n)
            return
        _K.put_repeated(self._chunks, item, n, CHUNK)
        self._n += n

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, i: int) -> T: ...

    @overload
    def __getitem__(self, i: slice) -> list[T]: ...

    def __getitem__(self, i: int | slice) -> T | list[T]:
        if isinstance(i, slice):
            start, stop, step = i.indices(self._n)
            if step != 1:
                return [self[k] for k in range(start, stop, step)]
            out: list[T] = []
            while start < stop:
                chunk = self._chunks[start // CHUNK]
                k = start % CHUNK
                part = chunk[k : k + stop - start]
                out.extend(part)
                start += len(part)
            return out
        if i < 0:
            i += self._n
        if not 0 <= i < self._n:
            raise IndexError("index out of range")
        return self._chunks[i // CHUNK][i % CHUNK]  # type: ignore[no-any-return]

    def __iter__(self) -> Iterator[T]:
        for chunk in list(self._chunks):
            yield from list(chunk) if chunk is self._chunks[-1] else chunk

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Chunked | list | tuple):
            return len(self) == len(other) and all(a == b for a, b in zip(self, other, strict=True))
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"{type(self).__name__}({list(self)!r})"

    def copy(self) -> Chunked[T]:
        """A copy sharing the full chunks (O(1) in the length)."""
        twin = type(self)()
        twin._chunks, twin._n = list(self._chunks), self._n
        if twin._chunks:
            twin._chunks[-1] = list(twin._chunks[-1])
        return twin

    def __deepcopy__(self, memo: dict[int, Any]) -> Chunked[T]:
        twin = self.copy()
        memo[id(self)] = twin
        return twin
