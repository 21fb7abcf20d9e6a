"""The explorer in a real browser, served by Voila."""

import asyncio
import json
import re
import threading
import time
import urllib.request
import uuid

from tornado import gen, websocket

from helpers import OUTPUT as _OUT

OUTPUT = _OUT / "browser"

from serving import DRAWN_JS, OPEN


def drawn(page, i):
    """What figure i (0 trace, 1 spectrum, 2 phase portrait) currently draws."""
    return page.evaluate(DRAWN_JS, i)


def test_explorer_renders_and_follows_random_error(voila, browser):
    url, _ = voila
    page = browser.new_page(viewport={"width": 1400, "height": 1100})
    page.goto(url, **OPEN)
    page.wait_for_selector("text=f_m = 1100 Hz", timeout=90_000)
    page.wait_for_function(f"({DRAWN_JS})(2).length > 1000", timeout=30_000)
    trace, spectrum, phase = (drawn(page, i) for i in range(3))
    assert len(trace) > 1000 and len(spectrum) > 1000
    page.get_by_role("checkbox", name="random transmission error").click()
    deadline = time.time() + 30
    while (drawn(page, 0) == trace or drawn(page, 1) == spectrum or drawn(page, 2) == phase) \
            and time.time() < deadline:
        time.sleep(0.05)
    assert drawn(page, 0) != trace and drawn(page, 1) != spectrum and drawn(page, 2) != phase
    text = page.inner_text("body")
    assert "Traceback" not in text and "⚠" not in text and "Error" not in text
    OUTPUT.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(OUTPUT / "explorer.png"), full_page=True)
    page.close()


def test_preset_from_the_query_string(voila, browser):
    url, _ = voila
    page = browser.new_page()
    page.goto(url + "?preset=unity", **OPEN)
    page.wait_for_selector("text=unity pair", timeout=90_000)
    assert "f_m = 1867 Hz" in page.inner_text("body")
    page.close()


#: JavaScript: the tick labels of the y axis of the first figure (the trace)
Y_TICKS_JS = """() => Array.from(document.querySelectorAll('.bqplot.figure')[0].querySelectorAll('g.axis'))
  .map(a => Array.from(a.querySelectorAll('g.tick text')).map(t => t.textContent))
  .find(labels => labels.includes('0') && labels.some(l => l.startsWith('-')))"""


def test_an_axis_is_labelled_in_the_format_its_new_range_asks_for(voila, browser):
    """One run that takes the trace from ±3600 to ±24 000 m/s² (5000 -> 7000 rpm, the speed typed
    in) changes the y axis's number format with its data. The page labelled the new ticks in the
    old format ("-2e+4 … 1e+4, 2e+4") when the format came after the data: redrawing an axis for
    new data is a transition, which wrote its labels over the new format's. Teeth kept in contact
    (a linear model, one periodic orbit), so the amplitude does not hang on the machine's rounding
    as a separating, chaotic run's does."""
    url, _ = voila
    page = browser.new_page(viewport={"width": 1400, "height": 1100})
    page.goto(url + "?tooth_separation=false&speed_rpm=5000", **OPEN)
    page.wait_for_selector("text=f_m = 2750 Hz", timeout=90_000)

    def values():
        return [float(label.replace("\u2212", "-")) for label in page.evaluate(Y_TICKS_JS)]

    assert max(map(abs, values())) < 1e4                 # the old format (.4~g) writes these in full
    readout = page.locator(".widget-slider", has_text="speed (rpm)").locator(".widget-readout")
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type("7000")
    page.keyboard.press("Enter")
    page.wait_for_selector("text=f_m = 3850 Hz", timeout=30_000)
    page.wait_for_function(f"({Y_TICKS_JS})().some(l => Math.abs(Number(l.replace('\u2212', '-'))) >= 1e4)",
                           timeout=10_000)               # the new range drawn
    time.sleep(0.5)                                       # (a transition still pending would land by now)
    labels = page.evaluate(Y_TICKS_JS)
    assert not any("e" in label for label in labels), labels    # .4~g would write 20000 as 2e+4
    assert max(map(abs, values())) >= 2e4, labels
    page.close()


def test_voila_refuses_execute_requests_from_a_crafted_client(voila, tmp_path):
    url, log = voila
    html = urllib.request.urlopen(url).read().decode()
    kernel_id = re.findall(r"""kernelId": ["']([0-9a-zA-Z-]+)["']""", html)[0]
    marker = tmp_path / "executed"
    ws_url = url.replace("http://", "ws://") + f"api/kernels/{kernel_id}/channels?session_id={uuid.uuid4()}"
    msg = {"header": {"msg_id": uuid.uuid4().hex, "username": "x", "session": uuid.uuid4().hex,
                      "msg_type": "execute_request", "version": "5.3"},
           "metadata": {}, "parent_header": {}, "buffers": [], "channel": "shell",
           "content": {"code": f"open({str(marker)!r}, 'w').write('pwned')", "silent": False,
                       "store_history": False, "user_expressions": {}, "allow_stdin": False,
                       "stop_on_error": True}}

    async def attack():
        conn = await websocket.websocket_connect(ws_url)
        await conn.write_message(json.dumps(msg))
        replies = []
        try:
            while True:
                reply = await gen.with_timeout(time.time() + 3, conn.read_message())
                if reply is None:
                    break
                replies.append(json.loads(reply) if isinstance(reply, str) else reply)
        except gen.TimeoutError:
            pass
        conn.close()
        return replies

    replies = []                    # Playwright owns this thread's event loop: attack from another
    worker = threading.Thread(target=lambda: replies.extend(asyncio.run(attack())))
    worker.start()
    worker.join(30)
    assert not marker.exists()
    assert not [r for r in replies if isinstance(r, dict) and r.get("msg_type") == "execute_reply"]
    assert 'Received message of type "execute_request", which is not allowed' in log.read_text()


def test_noise_app_renders_its_spectrum_and_loads(browser, tmp_path):
    """apps/noise.ipynb in Voila: the level spectrum and the pair loads are drawn, no error text."""
    from serving import start_voila, stop
    import pathlib
    root = pathlib.Path(__file__).resolve().parents[2]
    proc, url = start_voila(root / "apps" / "noise.ipynb", OUTPUT / "voila-noise.log")
    try:
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.goto(url, **OPEN)
        page.wait_for_selector("text=f_m = 1867 Hz", timeout=90_000)
        page.wait_for_function(f"({DRAWN_JS})(1).length > 100", timeout=30_000)
        assert len(drawn(page, 0)) > 100
        text = page.inner_text("body")
        assert "physical estimate" in text and "Traceback" not in text and "⚠" not in text
        page.screenshot(path=str(OUTPUT / "noise.png"), full_page=True)
        page.close()
    finally:
        stop(proc)
