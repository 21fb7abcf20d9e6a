"""The explorer's stiffness upload in a real browser: a file past the limit is refused in the
page, saying how large a file may be, and never sent (past tornado's 10 MiB websocket message
limit the server would drop the page's connection); a table within it is taken."""

from gearlab import presets, save_stiffness_csv


def test_an_oversized_upload_is_refused_in_the_page_and_a_table_is_taken(voila, browser, tmp_path):
    url, _ = voila
    page = browser.new_page(viewport={"width": 1400, "height": 1100})
    sent = []                                                                    # frames to the kernel, bytes
    page.on("websocket", lambda ws: ws.on("framesent", lambda frame: sent.append(len(frame))))
    page.goto(url, timeout=120_000)
    page.wait_for_selector("text=f_m = 1100 Hz", timeout=90_000)
    assert page.get_by_text("at most 2.0 MB").is_visible()                       # said before choosing
    chooser = page.get_by_label("stiffness CSV")
    chooser.set_input_files({"name": "big.csv", "mimeType": "text/csv", "buffer": b"1" * (12 << 20)})
    page.wait_for_selector("text=big.csv is 12.6 MB; a file here may be at most 2 MB", timeout=30_000)
    assert sent and not any(n > 1 << 20 for n in sent)                           # nothing large went out
    table = tmp_path / "k.csv"
    save_stiffness_csv(table, presets.study_pair(), 50)
    chooser.set_input_files(str(table))
    page.wait_for_selector("text=custom file stiffness", timeout=60_000)         # the connection held
    assert page.get_by_text("at most 2.0 MB").is_visible()                       # the refusal is gone
    page.close()
