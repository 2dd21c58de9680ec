"""Tables of a scenario's observation rows and reward terms, made when the site is built.

``{scenario-rows} scenarios/paper.toml`` and ``{scenario-terms} scenarios/paper.toml`` render
what ``sumo-acl describe`` prints (:func:`sumo_acl.envs.observation.describe_rows`,
:func:`sumo_acl.envs.reward.describe_terms`), so the pages say what the code does.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.util.docutils import SphinxDirective

ROOT = Path(__file__).resolve().parents[2]


def _table(header: tuple[str, str], rows: list[tuple[str, str]]) -> nodes.table:
    table = nodes.table()
    group = nodes.tgroup(cols=2)
    table += group
    group += [nodes.colspec(colwidth=1), nodes.colspec(colwidth=5)]

    def row(cells: tuple[str, str]) -> nodes.row:
        out = nodes.row()
        for text in cells:
            entry = nodes.entry()
            entry += nodes.paragraph(text=text)
            out += entry
        return out

    head = nodes.thead()
    head += row(header)
    body = nodes.tbody()
    for cells in rows:
        body += row(cells)
    group += [head, body]
    return table


class _ScenarioTable(SphinxDirective):
    required_arguments = 1

    def scenario(self) -> Any:
        from sumo_acl.scenario import load_scenario

        path = ROOT / self.arguments[0]
        self.env.note_dependency(str(path))
        return load_scenario(path)


class ScenarioRows(_ScenarioTable):
    """The observation's rows of a scenario."""

    def run(self) -> list[nodes.Node]:
        """The table of rows and their meaning."""
        from sumo_acl.envs.observation import describe_rows

        return [_table(("row", "holds"), describe_rows(self.scenario().observation))]


class ScenarioTerms(_ScenarioTable):
    """The reward terms of a scenario, with its constants."""

    def run(self) -> list[nodes.Node]:
        """The table of terms and what each pays."""
        from sumo_acl.envs.reward import describe_terms

        return [_table(("term", "pays"), describe_terms(self.scenario().reward))]


def setup(app: Any) -> dict[str, Any]:
    """Register the directives with Sphinx."""
    app.add_directive("scenario-rows", ScenarioRows)
    app.add_directive("scenario-terms", ScenarioTerms)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
