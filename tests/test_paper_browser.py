"""The report in a real headless browser (Debian chromium, installed by `make browser`).

The browser is driven through the DevTools protocol over its pipe (--remote-debugging-pipe:
NUL-terminated JSON on file descriptors 3 and 4), so no driver and no network port is needed.
The page must load without console messages of level error, without uncaught exceptions and
without failed loads, and its screenshot must not be blank. Two controls show the checks can
fail: a page with a broken image and a console.error is caught, a blank page reads as blank.
"""

from __future__ import annotations

import base64
import fcntl
import io
import json
import os
import select
import shutil
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


def _chromium() -> str:
    found = shutil.which("chromium")
    if found:
        return found
    can_install = os.geteuid() == 0 and shutil.which("apt-get") is not None
    run = subprocess.run(
        ["make", "-s", "browser"], cwd=ROOT, capture_output=True, text=True, timeout=900
    )
    found = shutil.which("chromium")
    if found:
        return found
    if not can_install:
        pytest.skip("chromium is missing and cannot be installed here (needs root and apt-get)")
    raise AssertionError(f"make browser failed: {run.stdout[-2000:]}{run.stderr[-2000:]}")


class Browser:
    """A headless chromium and one page, spoken to over the DevTools pipe."""

    def __init__(self, exe: str, profile: Path) -> None:
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()
        # Move the child's ends above the standard numbers so dup2 onto 3 and 4 cannot clobber.
        hi_r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
        hi_w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
        for fd in (to_browser_r, from_browser_w):
            os.close(fd)

        def child_fds() -> None:
            os.dup2(hi_r, 3)
            os.dup2(hi_w, 4)

        self.proc = subprocess.Popen(
            [
                exe,
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--remote-debugging-pipe",
                f"--user-data-dir={profile}",
                "--no-first-run",
                "--no-default-browser-check",
                "--disable-extensions",
                "--hide-scrollbars",
                "about:blank",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            pass_fds=(3, 4),
            preexec_fn=child_fds,  # noqa: PLW1509 - the test process has no threads here
        )
        os.close(hi_r)
        os.close(hi_w)
        self._buf = b""
        self._id = 0
        self.events: list[dict[str, Any]] = []
        self.session = ""
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})[
            "sessionId"
        ]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable")
        self.call(
            "Emulation.setDeviceMetricsOverride",
            {"width": 1200, "height": 1500, "deviceScaleFactor": 1, "mobile": False},
        )

    def _read(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._from_browser], [], [], left)[0]:
                raise TimeoutError("no answer from chromium")
            chunk = os.read(self._from_browser, 1 << 20)
            if not chunk:
                raise ConnectionError("chromium closed the DevTools pipe")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        self._id += 1
        msg: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if self.session and not method.startswith("Target."):
            msg["sessionId"] = self.session
        os.write(self._to_browser, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + 60.0
        while True:
            m = self._read(deadline)
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method: str, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._read(deadline))

    def drain(self, seconds: float) -> None:
        deadline = time.monotonic() + seconds
        try:
            while True:
                self.events.append(self._read(deadline))
        except TimeoutError:
            pass

    def load(self, url: str) -> list[str]:
        """Open url, wait for the load event, return every error the page reported."""
        self.events.clear()
        self.call("Page.navigate", {"url": url})
        self.wait_for("Page.loadEventFired")
        self.drain(0.5)
        errors = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                errors.append(f"exception: {p['exceptionDetails'].get('text')}")
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                errors.append(f"console.{p['type']}: {p.get('args')}")
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                errors.append(f"log: {p['entry'].get('text')} {p['entry'].get('url', '')}")
        return errors

    def screenshot(self) -> np.ndarray:
        import matplotlib.image as mpimg

        data = self.call("Page.captureScreenshot", {"format": "png"})["data"]
        return np.asarray(mpimg.imread(io.BytesIO(base64.b64decode(data)), format="png"))

    def close(self) -> None:
        try:
            self.call("Browser.close")
        except (TimeoutError, ConnectionError, RuntimeError, OSError):
            pass
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        for fd in (self._to_browser, self._from_browser):
            os.close(fd)


def is_blank(img: np.ndarray) -> bool:
    """A screenshot is blank when (nearly) every pixel has one colour."""
    rgb = img[..., :3].reshape(-1, 3)
    # Share of pixels that differ visibly (> 4 % of full scale) from the most common colour
    # of the page (its background): text, tables and figures cover far more than 0.5 %.
    bg = np.median(rgb, axis=0)
    differs = np.any(np.abs(rgb - bg) > 0.04, axis=1)
    return bool(differs.mean() < 0.005 or rgb.std() < 0.01)


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Browser]:
    exe = _chromium()
    b = Browser(exe, tmp_path_factory.mktemp("chromium-profile"))
    try:
        yield b
    finally:
        b.close()


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from rotalign.paper.common import PaperConfig
    from rotalign.paper.report import build_report

    return build_report(
        PaperConfig.quick_config(runs=4, seed=3), tmp_path_factory.mktemp("r") / "p"
    )


def test_report_loads_cleanly_and_is_not_blank(browser: Browser, report: Path) -> None:
    errors = browser.load(report.as_uri())
    assert errors == []
    title = browser.call("Runtime.evaluate", {"expression": "document.title"})["result"]
    assert "paper reproduced" in title["value"]
    # Every figure decoded (an undecodable data URI has naturalWidth 0).
    widths = browser.call(
        "Runtime.evaluate",
        {
            "expression": "JSON.stringify([...document.images].map(i => i.naturalWidth))",
            "returnByValue": True,
        },
    )["result"]["value"]
    assert json.loads(widths) and min(json.loads(widths)) > 100
    sections = browser.call(
        "Runtime.evaluate",
        {"expression": "document.querySelectorAll('main > section h2').length"},
    )["result"]["value"]
    assert sections == 6
    # The front matter: the verdict table (one row per claim) before the contents, and the
    # schemes figure decoded.
    front = browser.call(
        "Runtime.evaluate",
        {
            "expression": "JSON.stringify([document.querySelectorAll('#summary tbody tr').length,"
            " document.querySelector('#fig-schemes img').naturalWidth,"
            " document.querySelectorAll('details').length])",
            "returnByValue": True,
        },
    )["result"]["value"]
    rows, width, folded = json.loads(front)
    assert rows >= 10 and width > 100 and folded >= 2
    assert not is_blank(browser.screenshot())


def test_the_checks_can_fail(browser: Browser, tmp_path: Path) -> None:
    bad = tmp_path / "bad.html"
    bad.write_text(
        '<!DOCTYPE html><html><body><p>x</p><img src="missing.png">'
        "<script>console.error('deliberate')</script></body></html>"
    )
    errors = browser.load(bad.as_uri())
    assert any("deliberate" in e for e in errors), errors
    assert any("missing.png" in e or "ERR_FILE_NOT_FOUND" in e for e in errors), errors
    blank = tmp_path / "blank.html"
    blank.write_text("<!DOCTYPE html><html><body></body></html>")
    assert browser.load(blank.as_uri()) == []
    assert is_blank(browser.screenshot())
