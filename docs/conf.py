"""Sphinx configuration of the sumo-acl documentation site.

Build (warnings are errors, cross-references checked):

    .venv/bin/sphinx-build -W -n -b html docs docs/_build/html
"""

from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
# The checkout's package first (an installed copy elsewhere must not be documented instead),
# then the site's own extension.
sys.path[:0] = [str(ROOT), str(DOCS / "_ext")]

project = "sumo-acl"
author = "the sumo-acl maintainers"
copyright = "2026, the sumo-acl maintainers"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinxarg.ext",
    "docstrings",
    "scenario_tables",
]

source_suffix = {".md": "markdown"}
exclude_patterns = ["_build", "_ext", "Thumbs.db", ".DS_Store"]
root_doc = "index"

# MyST: ``page.md#a-heading`` links are checked like page links; fenced ```{directive}``` only.
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]

html_theme = "furo"
html_title = "sumo-acl"
html_static_path: list[str] = []

autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True}

# Nitpicky: every reference to a sumo_acl name must resolve. References into other libraries
# (numpy, gymnasium, torch, stable-baselines3, the standard library) cannot be resolved without
# intersphinx, which downloads inventories at build time; they are ignored by name here.
nitpicky = True
suppress_warnings = ["myst.domains"]  # sphinx-argparse's domain cannot resolve "any" links
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|np|gymnasium|gym|torch|stable_baselines3|highway_env|libsumo|optuna)\b.*"),
    (r"py:.*", r"(abc|pathlib|collections|typing|argparse|dataclasses|multiprocessing|io|os)\b.*"),
    (r"py:.*", r"(Path|Any|Callable|Sequence|Iterable|Iterator|Mapping|Literal|Self|NDArray)"),
    (r"py:.*", r"(int|float|str|bool|bytes|dict|list|tuple|set|object|None|type)"),
    (r"py:.*", r"(SupportsFloat|ModuleType|TypeVar|Protocol|ObsType|ActType|RenderFrame)"),
]
