"""A report of one run: the standard figures of :mod:`gearlab.plot` (drawn by matplotlib), the
statistics and the configuration that regenerates it.

Three formats, chosen by the file name: ``.html`` (one self-contained page, the figures as
inline SVG, nothing fetched from outside), ``.png`` and ``.pdf`` (the figures with the run's
summary as the title). Needs matplotlib (``pip install 'gearlab[plot]'``).
"""

from __future__ import annotations

import html
import io
import json
import os

from .analysis import psd, std_table
from . import _atomic
from .io import config_of
from .plot import figure, views_of
from .plot.views import describe

__all__ = ["report_html", "save_report", "report_format", "FORMATS"]

#: what :func:`save_report` writes, by file suffix
FORMATS = ("html", "png", "pdf")


def _title(r) -> str:
    return (f"{r.pair.pinion.teeth}/{r.pair.gear.teeth} teeth, {r.operating.speed_rpm:g} rpm, "
            f"{r.operating.torque:g} N·m; f_m = {r.mesh_frequency:.1f} Hz; dt = {r.dt:.4g} s; "
            f"{len(r.t)} samples; gearlab {r.version}")


def _figure(r, shown=None):
    return figure(shown or views_of(r), title=_title(r))


def report_html(response) -> str:
    """The report of ``response`` as one self-contained HTML document.

    Parameters
    ----------
    response : Response
    """
    r = response
    from matplotlib import rc_context

    svg = io.StringIO()
    shown = views_of(r)
    with rc_context({"svg.fonttype": "none"}):                     # text stays text
        _figure(r, shown).savefig(svg, format="svg")
    svg_text = svg.getvalue()
    svg_text = svg_text[svg_text.index("<svg"):]                     # inline: no XML prologue
    # the figures' text alternative: the image named, and described by what each panel shows
    svg_text = svg_text.replace("<svg", '<svg role="img" aria-label="the standard figures of this run" '
                                'aria-describedby="figures-text"', 1)
    alt = "".join(f"<li>{html.escape(describe(v))}</li>" for v in shown)
    tab = std_table(r)
    rows = "".join(f"<tr><th>{m}</th>" + "".join(f"<td>{tab[f'{m}_{c}']:.4g}</td>" for c in ("x", "y", "theta"))
                   + "</tr>" for m in ("pinion", "gear"))
    peaks = "".join(f"<li>{pk.frequency:.1f} Hz: {html.escape(pk.label)}</li>" for pk in psd(r, "pinion_y").peaks())
    config = html.escape(json.dumps(config_of(r), indent=1))
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>gearlab report</title>
<style>body{{font-family:sans-serif;max-width:1400px;margin:20px}} td,th{{padding:2px 10px;text-align:right}}
pre{{background:#f5f5f5;padding:8px;font-size:11px}} svg{{max-width:100%;height:auto}}</style></head><body>
<h1>gearlab report</h1>
<p>{html.escape(_title(r))}.</p>
<figure>{svg_text}<figcaption><ul id="figures-text">{alt}</ul></figcaption></figure>
<h2>Standard deviation of the accelerations</h2>
<table><tr><th></th><th>x (m/s²)</th><th>y (m/s²)</th><th>θ (rad/s²)</th></tr>{rows}</table>
<h2>Lines near the mesh harmonics (pinion y)</h2><ul>{peaks}</ul>
<h2>Configuration (regenerates this run)</h2><pre>{config}</pre>
</body></html>
"""


def report_format(path: str | os.PathLike, format: str | None = None) -> str:
    """The report format for ``path``: ``format`` if given, else the file's suffix; raises
    ``ValueError`` naming the valid ones.

    Parameters
    ----------
    path : str or path-like
        The file to write.
    format : str, optional
        ``"html"``, ``"png"`` or ``"pdf"``.
    """
    fmt = format or os.path.splitext(os.fspath(path))[1].lstrip(".").lower()
    fmt = "html" if fmt == "htm" else fmt
    if fmt not in FORMATS:
        raise ValueError(f"report format {fmt or os.fspath(path)!r} is not one of {', '.join(FORMATS)} "
                         f"(give it as the file's suffix or with --format)")
    return fmt


def save_report(response, path: str | os.PathLike, format: str | None = None) -> None:
    """Write the report of ``response`` to ``path`` (atomically).

    Parameters
    ----------
    response : Response
    path : str or path-like
        The file to write.
    format : str, optional
        ``"html"``, ``"png"`` or ``"pdf"``; by default the suffix of ``path``.
    """
    format = report_format(path, format)
    if format == "html":
        text = report_html(response).encode()
        _atomic.write(path, lambda fh: fh.write(text))
    else:
        fig = _figure(response)
        _atomic.write(path, lambda fh: fig.savefig(fh, format=format, dpi=150))
