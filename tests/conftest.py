from __future__ import annotations

import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cross4(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The default network, freshly generated (the committed one is checked separately)."""
    from sumo_acl.netgen import JunctionSpec, generate

    return generate(JunctionSpec(), tmp_path_factory.mktemp("net") / "cross4").folder


@pytest.fixture
def virtual_display(monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """An Xvfb display for the tests of render_mode="human" (sumo-gui, pygame)."""
    import shutil
    import time

    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.fail("Xvfb is needed for this test; .ci/run installs it (apt-get install xvfb)")
    display = ":87"
    proc = subprocess.Popen([xvfb, display, "-nolisten", "tcp"], stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    monkeypatch.setenv("DISPLAY", display)
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
    yield display
    proc.terminate()
    proc.wait(timeout=10)
