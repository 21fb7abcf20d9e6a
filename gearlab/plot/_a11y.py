"""The page-wide accessibility fixes of :mod:`gearlab.ui.a11y`, as JavaScript and CSS: kept here,
below the widgets, so that every gearlab widget drawn in a page (a dashboard, a figure's text
alternative, the mesh picture) installs them, whatever else the page holds."""

from __future__ import annotations

import json

__all__ = ["INSTALL_JS", "CSS", "FOCUS"]

#: focus ring colour: 6.3:1 against white, 5.4:1 against the buttons' grey (#eeeeee)
FOCUS = "#1a5fb4"

#: the page's style sheet (see the module doc)
CSS = f"""
.jupyter-widgets button:focus-visible, .jupyter-widgets select:focus-visible,
.jupyter-widgets input[type=checkbox]:focus-visible, .jupyter-widgets summary:focus-visible,
.gearlab-mesh button:focus-visible, .gearlab-mesh input:focus-visible, .gearlab-alt-table summary:focus-visible,
.gearlab-question button:focus-visible, .gearlab-question input:focus-visible,
.noUi-handle:focus-visible, .widget-readout:focus-visible, .jp-OutputArea-output:focus-visible {{
  outline: 3px solid {FOCUS} !important; outline-offset: 2px !important; box-shadow: none !important;
}}
.gearlab-app {{ max-width: 100%; box-sizing: border-box; }}
.gearlab-app .widget-inline-hbox, .gearlab-app .widget-hbox {{ max-width: 100%; }}
@media (max-width: 640px) {{
  .gearlab-app .widget-hbox, .gearlab-app .widget-gridbox {{ display: flex !important; flex-direction: column !important; }}
  .gearlab-app .widget-inline-hbox {{ width: 100% !important; }}
  .gearlab-app .widget-inline-hbox .widget-label {{ width: auto !important; min-width: 0 !important; flex: 0 1 auto; }}
  .gearlab-app .widget-slider .slider-container {{ min-width: 60px; flex: 1 1 auto; }}
  .gearlab-app .gearlab-panel, .gearlab-app .bqplot.figure {{ min-width: 0 !important; width: 100% !important; }}
}}
"""

#: JavaScript: ``installPageFixes()`` applies the fixes (once a page), for any gearlab widget to call
INSTALL_JS = r"""
const CSS = __CSS__;
function fix(root) {
  for (const slider of root.querySelectorAll(".widget-slider, .widget-hslider, .widget-vslider")) {
    const label = slider.querySelector(".widget-label");
    const name = label ? (label.textContent || label.title || "").trim() : "";
    for (const handle of slider.querySelectorAll('[role="slider"]')) {
      if (name && handle.getAttribute("aria-label") !== name) handle.setAttribute("aria-label", name);
    }
  }
  for (const el of root.querySelectorAll(".gearlab-status")) {
    if (el.getAttribute("role") !== "status") { el.setAttribute("role", "status"); el.setAttribute("aria-live", "polite"); }
  }
  for (const el of root.querySelectorAll(".gearlab-disclosure")) {
    const open = String(el.classList.contains("mod-active"));
    if (el.getAttribute("aria-expanded") !== open) el.setAttribute("aria-expanded", open);
  }
  // (a wide equation scrolls its markdown cell sideways: that region too, whichever way it scrolls)
  for (const el of root.querySelectorAll(".jp-OutputArea-output, .widget-html-content, .widget-box, .jp-RenderedMarkdown")) {
    const style = getComputedStyle(el);
    const scrolls = (el.scrollHeight > el.clientHeight + 1 && /auto|scroll/.test(style.overflowY))
                 || (el.scrollWidth > el.clientWidth + 1 && /auto|scroll/.test(style.overflowX));
    if (scrolls && !el.hasAttribute("tabindex")) el.setAttribute("tabindex", "0");
  }
}
function installPageFixes() {
  if (window.__gearlabPageFixes) return;
  window.__gearlabPageFixes = true;
  const style = document.createElement("style"); style.id = "gearlab-a11y"; style.textContent = CSS;
  document.head.appendChild(style);
  let queued = false;
  const run = () => { queued = false; fix(document.body); };
  window.addEventListener("resize", () => { if (!queued) { queued = true; requestAnimationFrame(run); } });
  // (the mesh animation and the figures' captions change every frame or run: nothing to fix there)
  const ours = (m) => m.target && m.target.closest && m.target.closest(".gearlab-mesh, .gearlab-alt");
  const own = (m) => (m.target.nodeType === 3 ? {target: m.target.parentElement} : m);
  new MutationObserver((list) => {
    if (queued || list.every((m) => ours(own(m)))) return;
    queued = true; requestAnimationFrame(run);
  })
    .observe(document.body, {childList: true, subtree: true, attributes: true, attributeFilter: ["class"]});
  run();
}
"""

INSTALL_JS = INSTALL_JS.replace("__CSS__", json.dumps(CSS))
