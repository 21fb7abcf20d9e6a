"""The HTML report, and progress shown in a notebook as a widget."""

import json
import re


from gearlab import Scenario, presets, simulate
from gearlab import parallel
from gearlab.cli import main
from gearlab.io import parameters_from_config
from gearlab.report import report_html


def test_report_is_self_contained_and_regenerates_its_run(tmp_path):
    r = simulate(presets.study_pair(), presets.study_operating(), Scenario(random_error=True, seed=2), duration=0.05)
    text = report_html(r)
    assert text.count("<svg") == 1 and "<script" not in text
    for label in ("t (s)", "f (Hz)", "PSD ((m/s²)²/Hz)", "DTE velocity (m/s)"):      # matplotlib's SVG keeps text
        assert label in text
    assert not re.search(r'(src|href)\s*=\s*"https?:', text)          # nothing fetched from outside
    config = json.loads(re.search(r"<pre>(.*)</pre>", text, re.S).group(1).replace("&quot;", '"'))
    pair, op, sc = parameters_from_config(config)
    assert (pair, op, sc) == (r.pair, r.operating, r.scenario)
    out = tmp_path / "r.html"
    assert main(["report", "--duration", "0.02", "--out", str(out)]) == 0 and out.read_text().startswith("<!DOCTYPE html>")
    assert main(["report", "--out", str(tmp_path / "r.txt")]) == 2


def test_report_as_png_and_pdf(tmp_path):
    from matplotlib.image import imread
    png = tmp_path / "r.png"
    assert main(["report", "--duration", "0.02", "--format", "png", "--out", str(png)]) == 0
    image = imread(png)
    assert image.shape[0] > 300 and image.shape[1] > 1000 and image.std() > 0.05     # a picture, not a blank
    pdf = tmp_path / "r.pdf"
    assert main(["report", "--duration", "0.02", "--out", str(pdf)]) == 0 and pdf.read_bytes().startswith(b"%PDF")


def test_progress_is_a_tqdm_bar_that_counts_results_in_hand(capsys):
    bar = parallel.progress_bar(4, done=1)
    assert bar.bar.n == 1 and bar.bar.total == 4
    bar(3, 4)
    assert bar.bar.n == 3 and not bar.bar.disable
    bar(4, 4)
    assert "4/4" in capsys.readouterr().err
    seen = list(parallel.run_jobs(abs, [-1, -2, -3], workers=1, progress=True))
    assert sorted(r for _, r in seen) == [1, 2, 3] and "3/3" in capsys.readouterr().err


def test_progress_in_a_notebook_is_a_widget():
    import nbformat
    from helpers import execute_notebook
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        "from gearlab.parallel import progress_bar\nb = progress_bar(2)\nb(2, 2)\nimport tqdm.notebook\nprint(isinstance(b.bar, tqdm.notebook.tqdm))")])
    execute_notebook(nb, 60)
    outputs = nb.cells[0].outputs
    assert any("application/vnd.jupyter.widget-view+json" in o.get("data", {}) for o in outputs)
    assert "True" in "".join(o.get("text", "") for o in outputs)
