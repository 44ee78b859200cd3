"""The report's building blocks: what :mod:`pinarm.study.report.text` writes and
:mod:`pinarm.study.report.render` renders to Markdown and HTML."""

from __future__ import annotations

from dataclasses import dataclass

from pinarm.study.report.animations import AnimationFile
from pinarm.study.report.figures import FigureFile
from pinarm.study.report.table import Table


@dataclass(frozen=True)
class Heading:
    """A section heading of ``level`` 1 (the title) to 3."""

    level: int
    text: str


@dataclass(frozen=True)
class Paragraph:
    """A paragraph (Markdown's inline code, bold and italics allowed)."""

    text: str


@dataclass(frozen=True)
class Bullets:
    """A bullet list."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class TableBlock:
    """One of the report's tables."""

    table: Table


@dataclass(frozen=True)
class FigureBlock:
    """A written figure, shown with its title and caption."""

    figure: FigureFile


@dataclass(frozen=True)
class AnimationBlock:
    """A link to a written animation page."""

    animation: AnimationFile


Block = Heading | Paragraph | Bullets | TableBlock | FigureBlock | AnimationBlock
"""Any block of the report."""
