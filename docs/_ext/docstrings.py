"""Render the env docstrings' Gymnasium-style sections and pipe tables in autodoc.

The env classes document their spaces as Gymnasium's envs do, with ``## Heading`` sections and
markdown pipe tables, which help() and an editor show as they are. reStructuredText has
neither, so before autodoc parses a docstring this turns each heading into a rubric and each
pipe table into a ``list-table`` (a row whose first cell is empty continues the row above, as
the docstrings wrap long cells).
"""

from __future__ import annotations

import re
from typing import Any

HEADING = re.compile(r"^(\s*)#{2,4}\s+(.*\S)\s*$")
RULE = re.compile(r"^\s*\|[\s:|-]+\|\s*$")


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _table(rows: list[str], indent: str) -> list[str]:
    header, body = _cells(rows[0]), [_cells(r) for r in rows[2:]]
    merged: list[list[str]] = []
    for cells in body:
        if merged and not cells[0]:
            merged[-1] = [f"{a} {b}".strip() for a, b in zip(merged[-1], cells, strict=False)]
        else:
            merged.append(cells)
    out = [f"{indent}.. list-table::", f"{indent}   :header-rows: 1", ""]
    for cells in [header, *merged]:
        for i, cell in enumerate(cells):
            out.append(f"{indent}   {'* -' if i == 0 else '  -'} {cell or ' '}")
    return [*out, ""]


def convert(lines: list[str]) -> list[str]:
    """The docstring's lines with headings as rubrics and pipe tables as list-tables."""
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        heading = HEADING.match(line)
        if heading:
            out += [f"{heading.group(1)}.. rubric:: {heading.group(2)}", ""]
            i += 1
            continue
        if line.lstrip().startswith("|") and i + 1 < len(lines) and RULE.match(lines[i + 1]):
            end = i + 2
            while end < len(lines) and lines[end].lstrip().startswith("|"):
                end += 1
            indent = line[: len(line) - len(line.lstrip())]
            if out and out[-1].strip():
                out.append("")
            out += _table(lines[i:end], indent)
            i = end
            continue
        out.append(line)
        i += 1
    return out


def _process(app: Any, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    lines[:] = convert(lines)


def setup(app: Any) -> dict[str, Any]:
    """Register the docstring hook with Sphinx."""
    app.connect("autodoc-process-docstring", _process)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
