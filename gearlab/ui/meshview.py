"""The gears themselves, in motion: an animated picture of the mesh linked to its stiffness
curve and a time trace.

:class:`MeshView` draws both gears with involute teeth from the pair's real geometry, their
base circles, the line of action with its single- and double-contact zones shaded, and the
contact points travelling along it, each with the share of the load its pair carries (the
static sharing k_j / Σk). A cursor on the mesh stiffness over one period and on the DTE of a
run moves with the mesh phase. The animation runs in the browser; Python sends the geometry
once. The page exposes its state for tests: ``data-phase``, ``data-pairs`` and ``data-fps`` on
the widget's root.
"""

from __future__ import annotations

import math

import anywidget
import numpy as np
import traitlets

from ..geometry import contact_angles, gear_outline, rack_fillet
from ..params import GearPair, Operating
from ..plot._a11y import INSTALL_JS
from ..stiffness import mesh_stiffness

__all__ = ["MeshView"]

_ESM = r"""
const NS = "http://www.w3.org/2000/svg";
const mk = (tag, attrs, parent) => { const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v); if (parent) parent.appendChild(e); return e; };
const path = (xs, ys) => xs.map((x, i) => (i ? "L" : "M") + x.toFixed(3) + "," + (-ys[i]).toFixed(3)).join("") + "Z";
function plot(svg, xs, ys, w, h, colour, label, unit) {
  const lo = Math.min(...ys), hi = Math.max(...ys), pad = (hi - lo) * 0.1 || 1;
  const X = (x) => 40 + x * (w - 50), Y = (y) => h - 22 - (y - lo + pad) / (hi - lo + 2 * pad) * (h - 40);
  mk("rect", {x: 40, y: 10, width: w - 50, height: h - 32, fill: "none", stroke: "#999"}, svg);
  mk("polyline", {points: xs.map((x, i) => X(x) + "," + Y(ys[i])).join(" "), fill: "none", stroke: colour,
                  "stroke-width": 1.5}, svg);
  const t = mk("text", {x: 45, y: 24, "font-size": 11}, svg); t.textContent = label;
  const b = mk("text", {x: 40 + (w - 50) / 2, y: h - 6, "font-size": 10, "text-anchor": "middle"}, svg);
  b.textContent = "phase in the mesh period (1)";
  const [l0, l1] = [lo, hi].map((v) => { const l = mk("text", {x: 37, y: Y(v) + 3, "font-size": 9, "text-anchor": "end"}, svg);
    l.textContent = (Math.abs(v) >= 1e3 || Math.abs(v) < 1e-2) ? v.toExponential(2) : v.toFixed(2); return l; });
  const u = mk("text", {x: 4, y: 10 + (h - 32) / 2, "font-size": 9}, svg); u.textContent = unit;
  svg.setAttribute("role", "img");
  svg.setAttribute("aria-label", label + " from " + l0.textContent + " to " + l1.textContent + " " + unit +
                   ", over one mesh period; a red cursor marks the phase shown");
  return mk("line", {x1: X(0), x2: X(0), y1: 10, y2: h - 22, stroke: "#d62728", "stroke-width": 1.5}, svg);
}
function render({ model, el }) {
  installPageFixes();
  const g = model.get("geometry");
  const root = document.createElement("div");
  root.className = "gearlab-mesh";
  root.style.cssText = "font-family:sans-serif;font-size:12px;max-width:980px";
  el.appendChild(root);
  const uid = "gearlab-mesh-" + Math.random().toString(36).slice(2, 10);
  root.setAttribute("role", "group"); root.setAttribute("aria-label", "the gears in mesh, animated");
  const top = document.createElement("div"); top.style.cssText = "display:flex;flex-wrap:wrap;gap:8px";
  root.appendChild(top);
  // the whole pair, and a zoom on the mesh; the same drawing at two scales
  const views = [], span = g.tip[0] + g.centre + g.tip[1];
  for (const [w, box] of [[440, [-g.tip[0] * 1.03, -g.tip[1] * 1.05, span * 1.03, 2 * g.tip[1] * 1.05]],
                          [300, [g.pitch[0] - 3.2 * g.module, -3.2 * g.module, 6.4 * g.module, 6.4 * g.module]]]) {
    const svg = mk("svg", {width: w, height: 300, viewBox: box.join(" "), style: "background:#fff;border:1px solid #ddd;max-width:100%;height:auto",
                           role: "img", "aria-describedby": uid + "-status",
                           "aria-label": (views.length ? "close-up of the mesh" : "the pinion (left) and the gear (right)") +
                                         ": teeth, base circles and the line of action with its single- and double-contact zones"}, top);
    const px = box[2] / w;
    const pin = mk("g", {}, svg), gear = mk("g", {}, svg);
    mk("path", {d: path(g.pinion_x, g.pinion_y), fill: "#a8c5e6", stroke: "#1f4e79", "stroke-width": px}, pin);
    mk("path", {d: path(g.gear_x, g.gear_y), fill: "#f2c4a8", stroke: "#8a3b12", "stroke-width": px}, gear);
    mk("circle", {cx: 0, cy: 0, r: g.base[0], fill: "none", stroke: "#1f4e79", "stroke-dasharray": 4 * px + "," + 3 * px, "stroke-width": px}, svg);
    mk("circle", {cx: g.centre, cy: 0, r: g.base[1], fill: "none", stroke: "#8a3b12", "stroke-dasharray": 4 * px + "," + 3 * px, "stroke-width": px}, svg);
    const at = (s) => [g.pitch[0] + s * g.u[0], -(s * g.u[1])];
    const [ax, ay] = at(-g.tangent[0]), [bx, by] = at(g.tangent[1]);
    mk("line", {x1: ax, y1: ay, x2: bx, y2: by, stroke: "#555", "stroke-width": px}, svg);
    for (const [s0, s1, colour] of g.zones) {
      const [x0, y0] = at(s0), [x1, y1] = at(s1);
      mk("line", {x1: x0, y1: y0, x2: x1, y2: y1, stroke: colour, "stroke-width": 5 * px, opacity: 0.55}, svg);
    }
    if (w === 440) for (const [cx, name] of [[0, "pinion"], [g.centre, "gear"]]) {   // the whole pair: name each
      const t = mk("text", {x: cx, y: 0, "font-size": 14 * px, "text-anchor": "middle", fill: "#222"}, svg);
      t.textContent = name;
    }
    const dots = g.slots.map(() => mk("circle", {r: 0, fill: "#d62728", stroke: "black", "stroke-width": px}, svg));
    views.push({pin, gear, dots, at, px});
  }
  const legend = document.createElement("div");
  legend.innerHTML = "<span style='color:#a8c5e6'>■</span> pinion &nbsp; <span style='color:#f2c4a8'>■</span> gear &nbsp; " +
                     "<span style='color:#009e73'>■</span> double contact &nbsp; <span style='color:#e69f00'>■</span> single contact" +
                     " &nbsp; <span style='color:#d62728'>●</span> contact points, area ∝ load";
  root.appendChild(legend);
  const status = document.createElement("div"); status.className = "gearlab-mesh-status"; status.id = uid + "-status";
  status.style.cssText = "font-weight:bold;margin:4px 0"; root.appendChild(status);
  const plots = document.createElement("div"); plots.style.cssText = "display:flex;flex-wrap:wrap;gap:8px";
  root.appendChild(plots);
  const ks = mk("svg", {width: 440, height: 150}, plots), ts = mk("svg", {width: 440, height: 150}, plots);
  const kcursor = plot(ks, g.phase, g.stiffness, 440, 150, "black", "mesh stiffness k(t)", "N/m");
  const tcursor = plot(ts, g.trace_phase, g.trace, 440, 150, "#cc79a7", "DTE over one mesh period", "m");
  const controls = document.createElement("div"); controls.style.cssText = "display:flex;gap:10px;align-items:center";
  controls.style.flexWrap = "wrap";
  const play = document.createElement("button"); play.type = "button"; play.className = "gearlab-mesh-play";
  const speedLabel = document.createElement("label"); speedLabel.textContent = " mesh periods per second ";
  const speed = document.createElement("input"); speed.type = "range"; speed.min = 0.05; speed.max = 2; speed.step = 0.05;
  speed.value = model.get("speed"); speed.id = uid + "-speed"; speedLabel.htmlFor = speed.id;
  const phaseLabel = document.createElement("label"); phaseLabel.textContent = " phase ";
  const slider = document.createElement("input"); slider.type = "range"; slider.min = 0; slider.max = 0.999; slider.step = 0.001;
  slider.id = uid + "-phase"; phaseLabel.htmlFor = slider.id;
  controls.append(play, speedLabel, speed, phaseLabel, slider);
  root.appendChild(controls);

  // a student who asked the system for less motion gets the picture still, and starts it
  let phase = 0, running = !window.matchMedia("(prefers-reduced-motion: reduce)").matches;
  let last = performance.now(), frames = 0, since = last;
  const label = () => { play.textContent = running ? "pause" : "play";
                        play.setAttribute("aria-label", (running ? "pause" : "play") + " the animation"); };
  label();
  const n = g.phase.length;
  const draw = () => {
    const i = Math.min(n - 1, Math.floor(phase * n));
    let pairs = 0, total = 0;
    g.slots.forEach((_, j) => { total += g.slot_stiffness[j][i]; });
    const shares = g.slots.map((_, j) => { const k = g.slot_stiffness[j][i]; if (k > 0) pairs += 1; return total > 0 ? k / total : 0; });
    const rot = g.rate.map((r, m) => (g.angle0[m] + r * phase) * 180 / Math.PI);
    for (const v of views) {
      v.pin.setAttribute("transform", "rotate(" + (-rot[0]) + ")");
      v.gear.setAttribute("transform", "translate(" + g.centre + ",0) rotate(" + (-rot[1]) + ")");
      v.dots.forEach((d, j) => {
        const s = g.s_start + (phase + j) * g.pitch_base;
        const [x, y] = v.at(s);
        d.setAttribute("cx", x); d.setAttribute("cy", y);
        d.setAttribute("r", shares[j] > 0 ? (2 + 6 * Math.sqrt(shares[j])) * v.px : 0);
      });
    }
    const X = 40 + phase * 390;
    for (const c of [kcursor, tcursor]) { c.setAttribute("x1", X); c.setAttribute("x2", X); }
    const [, single, ] = g.zones;
    const where = (s) => (Math.abs(s) < 0.05 ? "at the pitch point" : Math.abs(s).toFixed(1) + " mm " +
                          (s < 0 ? "before" : "past") + " the pitch point") +
                         (s >= single[0] && s <= single[1] ? ", alone" : ", sharing");
    const loads = shares.map((x, j) => [x, g.s_start + (phase + j) * g.pitch_base]).filter(([x]) => x > 0)
      .map(([x, s]) => (x * g.load / 1000).toFixed(2) + " kN " + where(s)).join(" + ");
    status.textContent = pairs + (pairs === 1 ? " pair" : " pairs") + " in contact along the line of action: " + loads +
                         "   (phase " + phase.toFixed(3) + ", k = " + (total / 1e9).toFixed(3) + " GN/m)";
    root.dataset.phase = phase.toFixed(4); root.dataset.pairs = pairs; root.dataset.cursor = X.toFixed(2);
    slider.value = phase;
  };
  const tick = (now) => {
    if (!root.isConnected) return;
    const dt = Math.min(0.1, (now - last) / 1000); last = now;
    if (running) phase = (phase + dt * Number(speed.value)) % 1;
    draw();
    frames += 1;
    if (now - since > 1000) { root.dataset.fps = (frames * 1000 / (now - since)).toFixed(1); frames = 0; since = now; }
    requestAnimationFrame(tick);
  };
  play.addEventListener("click", () => { running = !running; label(); });
  slider.addEventListener("input", () => { running = false; label(); phase = Number(slider.value); draw(); });
  draw();
  requestAnimationFrame(tick);
}
export default { render };
"""


def _mm(a) -> list:
    return [round(float(v) * 1e3, 4) for v in np.asarray(a)]


class MeshView(anywidget.AnyWidget):
    """An animated picture of the pair in mesh (see the module doc).

    Parameters
    ----------
    pair : GearPair
        Its geometry draws the teeth; its potential-energy stiffness gives the contact and
        the load shares.
    operating : Operating, optional
        The load (N = T / r_bp, shared by the pairs) and the run of the trace (default: the
        pair's preset point, 2000 rpm and 2340.7 N·m).
    response : Response, optional
        The run whose DTE the trace shows over its last mesh period (default: a short
        deterministic run at ``operating``).
    """

    _esm = INSTALL_JS + _ESM
    geometry = traitlets.Dict().tag(sync=True)
    speed = traitlets.Float(0.5).tag(sync=True)

    def __init__(self, pair: GearPair, operating: Operating | None = None, response=None):
        from ..simulate import simulate
        operating = operating or Operating(2000.0, 2340.7)
        super().__init__()
        self.pair = pair
        self.response = response or simulate(pair, operating, duration=20 / pair.mesh_frequency(operating))
        self.geometry = self._geometry(pair, operating, self.response)

    @staticmethod
    def _geometry(pair: GearPair, operating: Operating, response) -> dict:
        z = (pair.pinion.teeth, pair.gear.teeth)
        alpha = pair.pressure_angle
        s0, s1 = pair.path_of_contact
        pb = pair.base_pitch
        outlines = [gear_outline(zi, rb, ra, rf, alpha,
                                 fillet=rack_fillet(zi, pair.module, alpha, pair.addendum, pair.dedendum))
                    for zi, rb, ra, rf in zip(z, pair.base_radius, pair.tip_radius, pair.root_radius)]
        k = mesh_stiffness(pair, n=360)
        f_m = response.mesh_frequency
        n = max(2, int(round(response.sample_rate / f_m)))
        trace = response.dte[-n - 1:]
        rbp, rbg = pair.base_radius
        return {
            "module": pair.module * 1e3, "centre": pair.centre_distance * 1e3,
            "pitch": _mm(pair.pitch_radius), "base": _mm(pair.base_radius), "tip": _mm(pair.tip_radius),
            "pinion_x": _mm(outlines[0][0]), "pinion_y": _mm(outlines[0][1]),
            "gear_x": _mm(outlines[1][0]), "gear_y": _mm(outlines[1][1]),
            "u": [math.sin(alpha), math.cos(alpha)], "tangent": _mm([rbp * math.tan(alpha), rbg * math.tan(alpha)]),
            "s_start": s0 * 1e3, "pitch_base": pb * 1e3,
            "zones": [[s0 * 1e3, (s1 - pb) * 1e3, "#009e73"], [(s1 - pb) * 1e3, (s0 + pb) * 1e3, "#e69f00"],
                      [(s0 + pb) * 1e3, s1 * 1e3, "#009e73"]],
            "angle0": list(contact_angles(z, pair.base_radius, alpha, s0)),
            "rate": [2 * math.pi / z[0], -2 * math.pi / z[1]],
            "slots": list(range(k.pairs.shape[0])),
            "phase": [float(p) for p in k.phase], "stiffness": [float(v) for v in k.stiffness],
            "slot_stiffness": [[float(v) for v in row] for row in k.pairs],
            "load": operating.torque / rbp,
            "trace_phase": [float(p) for p in np.linspace(0, 1, len(trace))],
            "trace": [float(v) for v in trace],
        }
