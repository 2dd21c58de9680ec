"""Bridges to other RL libraries; each is an optional extra, imported only when asked for.

``sumo_acl.integrations.sb3``: the curricula with stable-baselines3 (``pip install
'sumo-acl[sb3]'``).
"""

from __future__ import annotations

from types import ModuleType

#: What to tell a user whose Python has no stable-baselines3.
SB3_MISSING = (
    "stable-baselines3 is not installed; install the extra: pip install 'sumo-acl[sb3]' "
    "(scripts/setup.sh installs it)"
)


def require_sb3() -> ModuleType:
    """The ``sumo_acl.integrations.sb3`` module, or a one-line ``RuntimeError`` without SB3."""
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        raise RuntimeError(SB3_MISSING) from None
    from sumo_acl.integrations import sb3

    return sb3
