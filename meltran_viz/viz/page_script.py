"""A small script the page runs once: four defects of viser's client, mended where the user acts.

viser's client (its React bundle, not ours to change) has three ways of losing what
a user typed or pressed, and one of doing more than was asked; the intro's hidden image runs this script once per tab
(as it sets the page title, ``gui.intro_html``):

- **Number boxes drop letters.** The boxes of the Speed and Time sliders and of
  *Segment #* keep only digits, '.' and '-': "1e9" became 19 and "1e-2" became 12,
  silently. Here a typed character the box would drop is refused before it reaches
  the box, with a one-line message at the box (the browser's own validity bubble,
  also in its ``validationMessage``); a pasted or filled number in scientific
  notation ("1e-2") is entered as the plain decimal it means ("0.01").
- **A slider's box swallowed the time after a clamp.** When a box left with an
  out-of-range value (-5) clamped it itself, the next value typed into it was
  sometimes never sent (3.3, -5, 3.3: the second 3.3 was lost). Here the value
  is put in the slider's range, as if typed, just before the box would clamp it
  (and a box left empty, or holding a lone "-", shows the value in force again).
- **Inputs close together are merged.** The client sends GUI messages through one
  sender that keeps only the latest message of each 50 ms window, whatever the
  control: a second press of *Step*, or a typed value followed at once by a button,
  was lost when the two came within 50 ms, as when clicks queue up while the page
  is busy drawing. Here a click on a panel button or checkbox that comes within
  ``GAP_MS`` of the previous input is held and replayed, in order, once the sender
  has sent what came before it.
- **Arrow keys on a slider also turned the camera.** The camera's keyboard control
  (on the document) skips form fields but not a slider's handle. Here a key pressed
  on a slider stops at the page's body, after the slider has moved.
"""

from __future__ import annotations

import base64

GAP_MS = 120  # [ms] between a held click and the input before it: two of the client's 50 ms windows, and margin
HOLD_MAX_MS = 1500  # [ms] a click is never held longer than this

_SCRIPT = """
(() => {
  const GAP = %(gap)d, HOLD_MAX = %(hold)d;
  const PLAIN = /^-?[0-9]*[.]?[0-9]*$/;
  const isBox = (el) => el instanceof HTMLInputElement && el.classList.contains("mantine-NumberInput-input");
  const plain = (n) => n.toLocaleString("en-US", { useGrouping: false, maximumFractionDigits: 20 });
  const refuse = (el, text) => {
    el.setCustomValidity(text);
    el.reportValidity();
  };
  const clear = (el) => { el.setCustomValidity(""); delete el.dataset.meltranRefused; };
  document.addEventListener("beforeinput", (e) => {
    const el = e.target;
    if (!isBox(el)) return;
    if (!e.inputType.startsWith("insert")) { clear(el); return; }
    const data = e.data ?? (e.dataTransfer ? e.dataTransfer.getData("text/plain") : "");
    if (el.dataset.meltranRefused) {  // refused until the user deletes or leaves: the box shows what is in force
      e.preventDefault();
      el.reportValidity();
      return;
    }
    if (!data || PLAIN.test(data)) return;
    e.preventDefault();
    const text = data.trim();
    const value = text === "" ? NaN : Number(text);
    if (Number.isFinite(value) && /[eE]/.test(text)) {
      document.execCommand("insertText", false, plain(value));
      return;
    }
    const shown = text.length > 12 ? text.slice(0, 12) + "..." : text;
    el.dataset.meltranRefused = "1";
    refuse(el, `"${shown}" refused: this box takes digits, "." and "-" only (type 0.001, not 1e-3)`);
  }, true);
  const slider = (el) => {  // [min, max, value] of a slider's box, from the slider beside it
    const row = el.closest(".mantine-Flex-root");
    const thumb = row && row.querySelector(".mantine-Slider-root [role=slider]");
    if (!thumb) return null;
    return ["aria-valuemin", "aria-valuemax", "aria-valuenow"].map((a) => Number(thumb.getAttribute(a)));
  };
  const setText = (el, text) => {  // as if typed: the box's own handlers see an input event
    Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set.call(el, text);
    el.dispatchEvent(new Event("input", { bubbles: true }));
  };
  const clamp = (el) => {  // an out-of-range value is put in range as a typed value, before the box clamps it;
    const range = slider(el), value = el.value.trim() === "" ? NaN : Number(el.value);  // none: the one in force
    if (range === null || !range.every(Number.isFinite)) return;
    const inside = Number.isFinite(value) ? Math.min(Math.max(value, range[0]), range[1]) : range[2];
    if (inside !== value) setText(el, plain(inside));
  };
  document.addEventListener("focusout", (e) => {
    if (!isBox(e.target)) return;
    clear(e.target);
    clamp(e.target);
  }, true);
  document.addEventListener("keydown", (e) => { if (isBox(e.target) && e.key === "Enter") clamp(e.target); }, true);

  const keepToSlider = (e) => {  // a key pressed on a slider is the slider's: not also the camera's
    if (e.target instanceof Element && e.target.closest("[role=slider]")) e.stopPropagation();
  };
  document.body.addEventListener("keydown", keepToSlider);  // after the page's own handlers, before the camera's
  document.body.addEventListener("keyup", keepToSlider);

  let last = -1e9;  // [ms] the last input the page sent or let through
  const note = () => { last = performance.now(); };
  document.addEventListener("input", note, true);
  // A slider sends as it is pressed, dragged and released (and by its keys); a pointer merely passing
  // over it sends nothing and holds no click.
  let dragging = false;
  for (const type of ["pointerdown", "pointermove", "pointerup", "keydown"]) {
    document.addEventListener(type, (e) => {
      const onSlider = e.target instanceof Element && e.target.closest(".mantine-Slider-root") !== null;
      if (dragging || (onSlider && type !== "pointermove")) note();  // a drag goes on off the slider
      if (type === "pointerdown") dragging = onSlider;
      if (type === "pointerup") dragging = false;
    }, true);
  }
  const held = [];
  let replaying = false;
  const target = (e) => {
    if (!(e.target instanceof Element) || e.target.closest("canvas")) return null;
    return e.target.closest("button[id], input[type=checkbox]");
  };
  const replay = () => {
    const wait = Math.max(0, last + GAP - performance.now());
    const first = held[0];
    if (wait > 0 && performance.now() - first.at < HOLD_MAX) { setTimeout(replay, wait); return; }
    held.shift();
    const el = (first.id && document.getElementById(first.id)) || first.el;
    if (el.isConnected) { replaying = true; el.click(); replaying = false; }
    note();
    if (held.length) setTimeout(replay, GAP);
  };
  document.addEventListener("click", (e) => {
    if (replaying) return;
    const el = target(e);
    if (el === null) return;
    if (held.length === 0 && performance.now() - last >= GAP) { note(); return; }
    e.preventDefault();
    e.stopImmediatePropagation();
    held.push({ el, id: el.id, at: performance.now() });
    if (held.length === 1) setTimeout(replay, Math.max(0, last + GAP - performance.now()));
  }, true);
})();
"""


def page_script() -> str:
    """The script's text (JavaScript)."""
    return _SCRIPT % {"gap": GAP_MS, "hold": HOLD_MAX_MS}


def page_script_html() -> str:
    """A hidden image whose failing load runs the script once in this tab (a second copy does nothing)."""
    code = base64.b64encode(page_script().encode()).decode()
    run = "if(!window.meltranPage){window.meltranPage=1;Function(atob(this.dataset.js))()}"
    return f'<img alt="" src="data:," style="display:none" data-js="{code}" onerror="{run}">'
