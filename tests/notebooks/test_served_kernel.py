"""A kernel as Voila serves it (SERVER_SOFTWARE=voila/…): an exception in a widget callback
reaches the page as one line, never a traceback with server paths, and kernel_info names no
versions; the same kernel outside Voila is left alone."""

import nbformat
import pytest

from helpers import execute_notebook

CELLS = ["""import gearlab.ui, ipywidgets as W
b = W.Button()
def boom(_):
    raise RuntimeError('secret /srv/path')
b.on_click(boom)
b.click()""",
         """k = get_ipython().kernel
print('VERSION', repr(k.kernel_info['implementation_version']), repr(k.kernel_info['language_info']['version']),
      repr(k.kernel_info['banner'].strip()))"""]


def _outputs(monkeypatch, served):
    if served:
        monkeypatch.setenv("SERVER_SOFTWARE", "voila/test")
    else:
        monkeypatch.delenv("SERVER_SOFTWARE", raising=False)
    nb = execute_notebook(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in CELLS]), 120)
    return [" ".join(str(o.get(k, "")) for k in ("text", "traceback", "ename", "evalue")) for o in nb.cells[0].outputs], \
        "".join(o.get("text", "") for o in nb.cells[1].outputs)


@pytest.mark.parametrize("served", [True, False])
def test_a_served_kernel_sends_no_traceback_or_versions(monkeypatch, served):
    first, second = _outputs(monkeypatch, served)
    text = " ".join(first)
    if served:
        assert "something went wrong here (RuntimeError)" in text
        assert "secret" not in text and "Traceback" not in text and ".py" not in text
        assert "VERSION '' '' ''" in second
    else:
        assert "secret /srv/path" in text                         # a notebook user sees their error
        assert "VERSION ''" not in second
