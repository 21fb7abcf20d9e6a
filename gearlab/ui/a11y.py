"""What the widget libraries leave out for assistive technology and the keyboard, put in from our
side: :class:`PageFixes` is an invisible widget a page shows once; in the browser it

* names every ipywidgets slider handle (noUiSlider's ``role="slider"`` element, which has no
  accessible name: axe's ``aria-input-field-name``; ipywidgets' open request for ARIA labels,
  jupyter-widgets/ipywidgets#2650, open since 2019) by its description, as sliders are drawn or redrawn;
* makes elements of class ``gearlab-status`` a polite live region (``role="status"``), so a
  dashboard's status line ("running…", the run's summary, a refusal) is read out as it changes;
* marks a toggle button of class ``gearlab-disclosure`` ``aria-expanded`` as it opens and closes
  the panel it shows;
* makes a scrolling output area reachable from the keyboard (axe's
  ``scrollable-region-focusable``: a region that scrolls gets ``tabindex="0"``);
* adds the page's style sheet :data:`CSS`: a visible focus ring of at least 3:1 on buttons,
  selects, checkboxes and summaries, and a one-column reflow of the dashboards at 320 CSS px.
"""

from __future__ import annotations

import html

import anywidget

from ..plot._a11y import CSS, FOCUS, INSTALL_JS

__all__ = ["PageFixes", "Listen", "CSS", "FOCUS"]


class PageFixes(anywidget.AnyWidget):
    """Invisible: shown once in a page, it applies the fixes of the module doc to every widget
    of the page, as they are drawn (a figure's text alternative and the mesh picture install
    them too)."""

    _esm = INSTALL_JS + """
function render({ el }) { el.style.display = "none"; installPageFixes(); }
export default { render };
"""


class Listen:
    """A play control for a run's sound (:mod:`gearlab.audio`): a button makes the WAV of the run
    on the panels, a player plays it when the student starts it (never by itself: WCAG 1.4.2),
    and a line states what it is and its gain. A new run takes the sound away until asked again
    (a slider storm sends no audio).

    Parameters
    ----------
    what : str
        What is heard, for the button (``"pinion acceleration"``).
    make : callable
        ``make() -> gearlab.audio.Sound`` of the run on the panels, or None before the first.
    """

    def __init__(self, what: str, make):
        import ipywidgets as W
        self._make = make
        self.button = W.Button(description=f"hear this run: {what}", icon="volume-up",
                               tooltip="make a few seconds of sound of this run, then press play",
                               layout=W.Layout(width="auto"))
        self.player = W.Audio(format="wav", autoplay=False, loop=False, controls=True,
                              layout=W.Layout(display="none"))
        self.note = W.HTML()
        self.button.on_click(lambda _: self.make())
        self.widget = W.VBox([W.HBox([self.button, self.player], layout=W.Layout(flex_flow="row wrap")), self.note])

    def make(self) -> None:
        """Put the sound of the current run in the player (and say its gain)."""
        sound = self._make()
        if sound is None:
            return
        self.player.value = sound.wav()
        self.player.layout.display = None
        self.note.value = f"<span style='font-size:12px'>{html.escape(sound.describe())}; press play to hear it</span>"

    def forget(self) -> None:
        """A new run: no sound until asked for again."""
        if self.player.layout.display != "none":
            self.player.layout.display = "none"
            self.note.value = "<span style='font-size:12px'>a new run: press the button to hear it</span>"
