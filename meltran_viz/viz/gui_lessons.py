"""The Lessons tab: one button per lesson, the explanation of the moment shown, Back and Next.

Callbacks only record an input; the session finds the moments in the walk log
(``lessons.key_moments``), plays to each and pauses there.
"""

from __future__ import annotations

import html
from collections.abc import Callable

import viser

from .inputs import Input, LessonMove, StartLesson
from .lessons import LESSONS, Lesson, Moment
from .safety import guarded

Emit = Callable[[Input], None]


def lesson_html(lesson: Lesson | None, moments: list[Moment], k: int, playing: bool) -> str:
    """The explanation box; data-* attributes say which lesson and moment (for scripts and tests)."""
    if lesson is None:
        body = "Pick a lesson: it loads its terrain and parameters, plays, and pauses at each key moment."
        return f'<div id="meltran-lesson" data-lesson="" data-moment="0" data-of="0" style="{_STYLE}">{body}</div>'
    head = f"<b>{html.escape(lesson.title)}</b><br><i>{html.escape(lesson.intro)}</i><br>"
    if k < 0:
        text = "Playing to the first key moment…"
    else:
        m = moments[k]
        where = f"Moment {k + 1} of {len(moments)}, t = {m.t:.2f} s"
        state = " (playing to it…)" if playing else ""
        text = f"<b>{where}</b>{state}<br>{html.escape(m.text)}"
    return (
        f'<div id="meltran-lesson" data-lesson="{lesson.key}" data-moment="{k + 1}" data-of="{len(moments)}" '
        f'data-t="{moments[k].t if k >= 0 else 0:.3f}" style="{_STYLE}">{head}{text}</div>'
    )


_STYLE = "font-size:0.85em;line-height:1.45;padding:0.3em 0.8em;background:#f6f8fa;border-radius:4px"


class LessonsPanel:
    """Lesson buttons, the explanation and Back / Next."""

    def __init__(self, gui: viser.GuiApi, emit: Emit) -> None:
        self._shown = ""
        for n, lesson in enumerate(LESSONS, start=1):
            b = gui.add_button(f"Lesson {n}: {lesson.short or lesson.title}", hint=f"{lesson.title}: {lesson.intro}")
            b.on_click(guarded(lambda _, key=lesson.key: emit(StartLesson(key)), "button lesson"))  # type: ignore[misc]
        self.gui_text = gui.add_html(lesson_html(None, [], -1, False))
        with gui.add_folder("Moments", expand_by_default=True):
            self.gui_back = gui.add_button("Back", hint="The previous key moment")
            self.gui_next = gui.add_button("Next", hint="Play on to the next key moment")
        self.gui_back.on_click(guarded(lambda _: emit(LessonMove(-1)), "button back"))
        self.gui_next.on_click(guarded(lambda _: emit(LessonMove(+1)), "button next"))

    def show(self, content: str) -> None:
        if content != self._shown:
            self._shown = self.gui_text.content = content
