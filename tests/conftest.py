from __future__ import annotations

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
