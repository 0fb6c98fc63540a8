"""The ``qcsep-figures`` directive: the list of figures the figures command writes, read from :data:`qcsep.cli.registry.REGISTRY`."""

from __future__ import annotations

from docutils import nodes
from sphinx.util.docutils import SphinxDirective


class FigureList(SphinxDirective):
    """One item per registry entry: its name, the notebook that shows it, what it is and its builder."""

    def run(self) -> list[nodes.Node]:
        from qcsep.cli.registry import REGISTRY

        items = nodes.bullet_list()
        for entry in REGISTRY:
            para = nodes.paragraph()
            para += nodes.literal(text=entry.name)
            para += nodes.Text(f" (notebook {entry.notebook}): {entry.description}; built by ")
            para += nodes.literal(text=f"qcsep.plots.{entry.build}")
            items += nodes.list_item("", para)
        return [items]


def setup(app):
    app.add_directive("qcsep-figures", FigureList)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
