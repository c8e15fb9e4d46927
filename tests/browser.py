"""Headless Chromium (Debian's package) driven by Playwright, for the viewer's browser tests
and benchmark (GUIDE §4 flags; SwiftShader WebGL since there is no GPU)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from contextlib import contextmanager

CHROMIUM = os.environ.get("SPHEREBODY_CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--enable-unsafe-swiftshader"]


@contextmanager
def chromium():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        try:
            yield browser
        finally:
            browser.close()


def open_page(browser, url: str, *, width: int = 1280, height: int = 800, timeout_ms: int = 30000):
    """A page at `url`, waited on until the viewer has drawn its first frame; its console
    errors are collected in ``page.errors``."""
    page = browser.new_page(viewport={"width": width, "height": height})
    page.errors = []
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.on("console", lambda m: m.type == "error" and page.errors.append(m.text))
    page.goto(url)
    page.wait_for_function("() => window.spherebodyViewer && (window.spherebodyViewer.ready === false || window.spherebodyViewer.firstFrameMs() >= 0)", timeout=timeout_ms)
    if not page.evaluate("window.spherebodyViewer.ready"):
        raise AssertionError(f"viewer failed: {page.evaluate('window.spherebodyViewer.error')}")
    return page


@contextmanager
def view_command(*args: str):
    """`spherebody view ARGS --no-browser` as a subprocess: yields (url, seconds to the URL)."""
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "spherebody.cli", "view", *args, "--no-browser"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = None
        for line in proc.stdout:
            m = re.search(r"(http://127\.0\.0\.1:\d+/\?token=\S+)", line)
            if m:
                url = m.group(1)
                break
        if url is None:
            raise AssertionError(f"spherebody view printed no URL: {proc.stderr.read()}")
        yield url, time.perf_counter() - start, start
    finally:
        proc.terminate()
        proc.wait(timeout=10)
