"""A self-contained HTML report of one run: the standard figures as inline SVG, the statistics
and the configuration that regenerates it. No plotting library and no network are needed to
write or to read it.
"""

from __future__ import annotations

import html
import json

import numpy as np

from .analysis import envelope, phase_portrait, psd, std_table
from .io import _atomic_write, config_of

__all__ = ["report_html", "save_report"]

_W, _H, _L, _B = 560, 300, 70, 45      # figure size and left/bottom margins, px


def _ticks(lo: float, hi: float, log: bool) -> list[float]:
    if log:
        return [10.0 ** k for k in range(int(np.floor(lo)), int(np.ceil(hi)) + 1)]
    return list(np.linspace(lo, hi, 5))


def _svg(title: str, series: list, xlabel: str, ylabel: str, log_y: bool = False,
         vlines=(), points=None) -> str:
    """A line plot: ``series`` is [(x, y, colour)], ``vlines`` [(x, label)], ``points`` (x, y)."""
    xs = np.concatenate([s[0] for s in series])
    ys = np.concatenate([s[1] for s in series])
    if log_y:
        ys = np.log10(np.maximum(ys, ys.max() * 1e-10))
    x0, x1, y0, y1 = float(xs.min()), float(xs.max()), float(ys.min()), float(ys.max())
    x1, y1 = (x1 if x1 > x0 else x0 + 1), (y1 if y1 > y0 else y0 + 1)

    def px(x):
        return _L + (np.asarray(x) - x0) / (x1 - x0) * (_W - _L - 10)

    def py(y):
        y = np.log10(np.maximum(y, 10 ** y0)) if log_y else np.asarray(y)
        return _H - _B - (y - y0) / (y1 - y0) * (_H - _B - 30)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{_W}" height="{_H}" font-family="sans-serif" font-size="11">',
           f'<text x="{_W / 2}" y="16" text-anchor="middle" font-size="13">{html.escape(title)}</text>',
           f'<rect x="{_L}" y="30" width="{_W - _L - 10}" height="{_H - _B - 30}" fill="none" stroke="#999"/>']
    for t in np.linspace(x0, x1, 5):
        out.append(f'<text x="{px(t):.1f}" y="{_H - _B + 14}" text-anchor="middle">{t:.4g}</text>')
    for t in _ticks(y0, y1, log_y):
        val = np.log10(t) if log_y else t
        if y0 - 1e-9 <= val <= y1 + 1e-9:
            out.append(f'<text x="{_L - 4}" y="{py(t):.1f}" text-anchor="end">{t:.2g}</text>')
    out.append(f'<text x="{_W / 2}" y="{_H - 8}" text-anchor="middle">{html.escape(xlabel)}</text>')
    out.append(f'<text transform="translate(14,{_H / 2}) rotate(-90)" text-anchor="middle">{html.escape(ylabel)}</text>')
    for x, label in vlines:
        out.append(f'<line x1="{px(x):.1f}" x2="{px(x):.1f}" y1="30" y2="{_H - _B}" stroke="#555" stroke-dasharray="4,3"/>'
                   f'<text x="{px(x):.1f}" y="42" text-anchor="middle">{html.escape(label)}</text>')
    for x, y, colour in series:
        pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(px(x), py(y)))
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1"/>')
    if points is not None:
        out += [f'<circle cx="{a:.1f}" cy="{b:.1f}" r="2" fill="black"/>' for a, b in zip(px(points[0]), py(points[1]))]
    return "\n".join(out + ["</svg>"])


def report_html(response) -> str:
    """The report of ``response`` as one HTML document."""
    r = response
    fm = r.mesh_frequency
    n = int(np.ceil(10 / fm * r.sample_rate))                      # the last ten mesh periods
    trace = [(*envelope(r.t[-n:], r.acceleration[f"{m}_y"][-n:], 400), c)
             for m, c in (("pinion", "#1f77b4"), ("gear", "#d62728"))]
    spec = psd(r, "pinion_y")
    keep = spec.frequency <= 3.5 * fm
    f, p = envelope(spec.frequency[keep], spec.density[keep], 400)
    x, v = phase_portrait(r, "dte")
    figures = [
        _svg("y acceleration, last ten mesh periods (blue pinion, red gear)", trace, "t (s)", "acceleration (m/s²)"),
        _svg("PSD of the pinion's y acceleration (Welch)", [(f, p, "#2ca02c")], "f (Hz)", "PSD ((m/s²)²/Hz)",
             log_y=True, vlines=[(fm, "f_m"), (2 * fm, "2f_m")]),
        _svg("phase portrait of the DTE", [(x[-2000:], v[-2000:], "#9467bd")], "DTE (m)", "DTE velocity (m/s)"),
    ]
    tab = std_table(r)
    rows = "".join(f"<tr><th>{m}</th>" + "".join(f"<td>{tab[f'{m}_{c}']:.4g}</td>" for c in ("x", "y", "theta"))
                   + "</tr>" for m in ("pinion", "gear"))
    peaks = "".join(f"<li>{pk.frequency:.1f} Hz: {html.escape(pk.label)}</li>" for pk in spec.peaks())
    config = html.escape(json.dumps(config_of(r), indent=1))
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>gearlab report</title>
<style>body{{font-family:sans-serif;max-width:1200px;margin:20px}} td,th{{padding:2px 10px;text-align:right}}
pre{{background:#f5f5f5;padding:8px;font-size:11px}}</style></head><body>
<h1>gearlab report</h1>
<p>{r.pair.pinion.teeth}/{r.pair.gear.teeth} teeth, {r.operating.speed_rpm:g} rpm, {r.operating.torque:g} N·m;
f_m = {fm:.1f} Hz; dt = {r.dt:.4g} s; {len(r.t)} samples from t = {r.t[0]:.4g} s; gearlab {html.escape(r.version)}.</p>
{''.join(figures)}
<h2>Standard deviation of the accelerations</h2>
<table><tr><th></th><th>x (m/s²)</th><th>y (m/s²)</th><th>θ (rad/s²)</th></tr>{rows}</table>
<h2>Lines near the mesh harmonics</h2><ul>{peaks}</ul>
<h2>Configuration (regenerates this run)</h2><pre>{config}</pre>
</body></html>
"""


def save_report(response, path) -> None:
    """Write the HTML report of ``response`` to ``path`` (atomically)."""
    text = report_html(response).encode()
    _atomic_write(path, lambda fh: fh.write(text))
