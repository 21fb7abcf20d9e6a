"""A student's page survives its kernel dying: the page says so, reloads, and gets its controls back."""

import os
import re
import signal

import psutil

from helpers import OUTPUT as _OUT
from serving import OPEN

OUTPUT = _OUT / "browser"


def kernel_process(kernel_id: str) -> psutil.Process:
    for p in psutil.process_iter(["cmdline"]):
        if any(kernel_id in part for part in (p.info["cmdline"] or [])):
            return p
    raise LookupError(kernel_id)


def test_a_dead_kernel_is_replaced_and_the_page_recovers_its_controls(voila, browser):
    url, _ = voila
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url + "?speed_rpm=3000", **OPEN)
    page.wait_for_selector("text=f_m = 1650 Hz", timeout=90_000)
    page.get_by_role("checkbox", name="random transmission error").click()
    page.wait_for_function("location.search.includes('random_error=true') && "
                           "location.search.includes('speed_rpm=3000')", timeout=30_000)
    kernel_id = re.findall(r"""kernelId": ["']([0-9a-zA-Z-]+)["']""", page.content())[0]
    os.kill(kernel_process(kernel_id).pid, signal.SIGKILL)       # the kernel dies (out of memory, say)
    page.wait_for_selector("text=The server lost this session", timeout=30_000)
    page.wait_for_selector("text=your settings are restored", timeout=120_000)
    text = page.inner_text("body")
    assert "f_m = 1650 Hz" in text and "⚠ " not in text.replace("⚠ The server lost", "")
    assert page.get_by_role("checkbox", name="random transmission error").is_checked()
    new_id = re.findall(r"""kernelId": ["']([0-9a-zA-Z-]+)["']""", page.content())[0]
    assert new_id != kernel_id
    page.screenshot(path=str(OUTPUT / "restored.png"), full_page=True)
    page.close()
