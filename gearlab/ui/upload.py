"""A file upload that says how large a file may be, and keeps to it in the page.

ipywidgets' ``FileUpload`` sends a file whole in one websocket message; past the server's limit
on a message (tornado's ``websocket_max_message_size``, 10 MiB) the server drops the connection
and the file is lost without a word. :class:`Upload` says its limit beside the button, refuses
a larger file in the page before sending anything, and the kernel refuses one that arrives
anyway (a page need not run this one's script).
"""

from __future__ import annotations

import anywidget
import traitlets

__all__ = ["Upload", "MAX_UPLOAD_BYTES"]

#: the largest file a dashboard takes, bytes: a table is tens of kB, and this stays well under
#: the 10 MiB a websocket message may hold
MAX_UPLOAD_BYTES = 2_000_000

_ESM = """
const mb = (n) => (n / 1e6).toFixed(n < 1e6 ? 2 : 1) + " MB";
function render({ model, el }) {
  const label = document.createElement("label");
  label.style.cssText = "display:flex;gap:8px;align-items:center;margin:2px 0;flex-wrap:wrap";
  const input = document.createElement("input");
  input.type = "file";
  input.accept = model.get("accept");
  const name = document.createElement("span");
  name.textContent = model.get("description");
  const note = document.createElement("span");
  note.setAttribute("role", "status");
  const say = () => {
    const refusal = model.get("refusal");
    note.style.color = refusal ? "#b00020" : "#555";
    note.textContent = refusal ? "⚠ " + refusal : "at most " + mb(model.get("max_bytes"));
  };
  model.on("change:refusal", say);
  say();
  input.addEventListener("change", async () => {
    const file = input.files[0];
    if (!file) return;
    input.value = "";
    if (file.size > model.get("max_bytes")) {        // not sent: the server would drop it
      model.send({ refused: file.name, size: file.size });
      return;
    }
    model.send({ name: file.name, size: file.size }, undefined, [await file.arrayBuffer()]);
  });
  // the limit (or a refusal) describes the file field; it is not part of its name
  note.id = "gearlab-upload-" + Math.random().toString(36).slice(2, 10);
  input.setAttribute("aria-describedby", note.id);
  label.append(name, input);
  const row = document.createElement("div");
  row.style.cssText = "display:flex;gap:8px;align-items:center;flex-wrap:wrap";
  row.append(label, note);
  el.appendChild(row);
}
export default { render };
"""


class Upload(anywidget.AnyWidget):
    """One file from the page, at most :data:`MAX_UPLOAD_BYTES`.

    Attributes
    ----------
    value : tuple
        ``({"name": str, "content": memoryview},)``, the last file taken (as
        ``ipywidgets.FileUpload`` gives it); observable.
    refusal : str
        Why the last file was not taken (its size against the limit), shown beside the button;
        empty once a file is taken.
    """

    _esm = _ESM
    accept = traitlets.Unicode(".csv").tag(sync=True)
    description = traitlets.Unicode("").tag(sync=True)
    max_bytes = traitlets.Int(MAX_UPLOAD_BYTES).tag(sync=True)
    refusal = traitlets.Unicode("").tag(sync=True)
    value = traitlets.Tuple()

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.on_msg(self._received)

    def _received(self, _widget, content, buffers) -> None:
        if not isinstance(content, dict):
            return
        name = str(content.get("name", content.get("refused", "the file")))[:120]
        size = sum(len(b) for b in buffers) if buffers else content.get("size", 0)
        size = size if isinstance(size, int) and not isinstance(size, bool) else 0
        if "refused" in content or len(buffers) != 1 or size > MAX_UPLOAD_BYTES:
            self.refusal = (f"{name} is {size / 1e6:.1f} MB; a file here may be at most "
                            f"{MAX_UPLOAD_BYTES / 1e6:g} MB" if size > MAX_UPLOAD_BYTES else f"{name} did not arrive")
            return
        self.refusal = ""
        self.value = ({"name": name, "content": memoryview(buffers[0])},)
