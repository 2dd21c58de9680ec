"""The package's import direction: sim below the backends, the backends below the envs."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def loaded_after(module: str) -> set[str]:
    """The sumo_acl modules a fresh interpreter has loaded after importing ``module``."""
    code = (
        "import json, sys, importlib; importlib.import_module(sys.argv[1]); "
        "print(json.dumps(sorted(m for m in sys.modules if m.startswith('sumo_acl'))))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, module], check=True, capture_output=True, text=True
    ).stdout
    return set(json.loads(out))


@pytest.mark.parametrize(
    "module", ["sumo_acl.backends.sumo", "sumo_acl.backends.highway", "sumo_acl.sim.placement"]
)
def test_backends_and_sim_never_import_the_envs(module: str) -> None:
    loaded = loaded_after(module)
    assert module in loaded
    # sumo_acl/__init__ registers the env ids (sumo_acl.envs itself, no env module); no
    # module of the envs may load.
    assert not {m for m in loaded if m.startswith("sumo_acl.envs.")}, sorted(loaded)


def test_sim_imports_no_backend() -> None:
    for module in ("sumo_acl.sim.events", "sumo_acl.sim.contact", "sumo_acl.sim.physics"):
        loaded = loaded_after(module)
        assert not {m for m in loaded if m.startswith(("sumo_acl.backends", "sumo_acl.envs."))}
