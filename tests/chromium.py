"""Headless Chromium for the browser tests of rbctrl's HTML exports.

One Chromium run loads a local file (``file://``) with a fresh profile, no network
services and software WebGL (SwiftShader), waits ``budget_ms`` of *virtual* time, then
writes a screenshot and prints the DOM. Pages written by rbctrl record script errors,
``console.error`` calls and Content-Security-Policy violations in ``#rbctrl-errors``; the
DOM dump is how a test reads them. Console lines on stderr (``--enable-logging=stderr``)
are a second channel for ``Uncaught`` errors raised before the hook exists.

:func:`require_chromium` skips the calling test (``pytest.skip``) when no Chromium binary
is installed, so the suite still passes on a machine without a browser.
"""

from __future__ import annotations

import html
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

__all__ = ["PageRun", "find_chromium", "require_chromium", "run_page"]

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",  # software WebGL without the deprecation fallback
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--disable-extensions",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-dev-shm-usage",
    "--enable-logging=stderr",
    "--v=0",
)


@dataclass(frozen=True)
class PageRun:
    """The outcome of one headless load: DOM after scripts ran, console lines, screenshot."""

    dom: str
    stderr: str
    screenshot: Path

    @property
    def page_errors(self) -> list[str]:
        """Messages the page recorded in ``#rbctrl-errors`` (empty when none)."""
        match = re.search(r'<pre id="rbctrl-errors"[^>]*>(.*?)</pre>', self.dom, re.S)
        text = html.unescape(match.group(1)) if match else ""
        return [line for line in text.splitlines() if line.strip()]

    @property
    def console_errors(self) -> list[str]:
        """Console lines that report an uncaught exception or a refused resource."""
        lines = [ln for ln in self.stderr.splitlines() if ":CONSOLE" in ln]
        return [ln for ln in lines if re.search(r"Uncaught|Refused to|SecurityError", ln)]

    def pixels(self) -> np.ndarray:
        """Screenshot as an (H, W, 3) float array in [0, 1]."""
        import matplotlib.image as mpimg

        return np.asarray(mpimg.imread(self.screenshot), dtype=float)[..., :3]


def find_chromium() -> str | None:
    """Path of a Chromium binary, or None (``$RBCTRL_CHROMIUM`` first, then the PATH)."""
    for name in (os.environ.get("RBCTRL_CHROMIUM"), "chromium", "chromium-browser"):
        if name and (found := shutil.which(name)):
            return found
    return None


def require_chromium() -> str:
    """Path of a Chromium binary; skips the calling test when there is none (fails in CI)."""
    found = find_chromium()
    if found is None:
        reason = "no chromium binary installed (apt-get install chromium)"
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail(f"CI=true forbids skipping a browser test: {reason}")
        pytest.skip(reason)
    return found


def run_page(
    page: Path,
    workdir: Path,
    *,
    window_size: tuple[int, int] = (800, 600),
    budget_ms: int = 4000,
    timeout_s: float = 45.0,
    attempts: int = 4,
) -> PageRun:
    """Load ``page`` in headless Chromium; return its DOM, console log and a screenshot.

    Chromium runs in its own process group with a fresh profile under ``workdir``; on
    timeout that process group (and only it) is killed and the load is tried again, up to
    ``attempts`` times: about one load in eight never returns from ``--virtual-time-budget``
    on this machine (measured), so from the third attempt on the page is captured after its
    load instead (``--timeout``), which has not hung in our measurements.
    """
    binary = require_chromium()
    shot = workdir / f"{page.stem}.png"
    for attempt in range(1, attempts + 1):
        profile = Path(tempfile.mkdtemp(prefix="chromium-profile-", dir=workdir))
        cmd = [
            binary,
            *CHROMIUM_FLAGS,
            f"--user-data-dir={profile}",
            f"--window-size={window_size[0]},{window_size[1]}",
            # Virtual time runs the page's animation loop for budget_ms; Chromium here now and
            # then never returns from it, so later attempts capture at load (--timeout).
            f"--virtual-time-budget={budget_ms}" if attempt <= 2 else f"--timeout={budget_ms}",
            f"--screenshot={shot}",
            "--dump-dom",
            page.resolve().as_uri(),
        ]
        proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
            text=True,
        )
        try:
            out, err = proc.communicate(timeout=timeout_s)
            break
        except subprocess.TimeoutExpired:
            # A browser that never returns is the environment, not the page: the page's
            # own errors are read from its DOM. Kill its process group and try again.
            os.killpg(proc.pid, signal.SIGKILL)
            _, err = proc.communicate()
            if attempt == attempts:
                pytest.fail(
                    f"chromium did not finish loading {page} within {timeout_s} s "
                    f"({attempts} attempts); last stderr:\n{(err or '')[-2000:]}"
                )
            warnings.warn(f"chromium hung on {page.name} (try {attempt}); retrying", stacklevel=2)
            time.sleep(5.0)
        finally:
            shutil.rmtree(profile, ignore_errors=True)
    if proc.returncode != 0 or not shot.is_file():
        pytest.fail(f"chromium failed on {page} (exit {proc.returncode}):\n{err[-3000:]}")
    return PageRun(dom=out, stderr=err, screenshot=shot)
