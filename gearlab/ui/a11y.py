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

import anywidget

from ..plot._a11y import CSS, FOCUS, INSTALL_JS

__all__ = ["PageFixes", "CSS", "FOCUS"]


class PageFixes(anywidget.AnyWidget):
    """Invisible: shown once in a page, it applies the fixes of the module doc to every widget
    of the page, as they are drawn (a figure's text alternative and the mesh picture install
    them too)."""

    _esm = INSTALL_JS + """
function render({ el }) { el.style.display = "none"; installPageFixes(); }
export default { render };
"""
