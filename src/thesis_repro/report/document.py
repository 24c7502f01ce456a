"""The building blocks of the report: sections holding figures, tables and text.

Every part of the report (the thesis's tables and figures, the findings, the corrected
physics, the analyses beyond the thesis) is a function returning :class:`Section` objects;
the page template (``templates/``) renders them. Anchors are stable ids: ``table-3``,
``figure-24``, ``section-findings`` …, so that the table of contents and the tests can find
every thesis table and figure number.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Figure:
    """A figure: inline SVG markup with its thesis number (None for figures of our own)."""

    anchor: str
    title: str
    svg: str
    caption: str = ""
    number: str | None = None


@dataclass(frozen=True)
class Table:
    """A table: column headers, rows of cells (text or numbers), and notes below it.

    ``cell_classes`` (same shape as ``rows``, optional) gives a CSS class per cell, e.g.
    ``ok``/``warn``/``fail``/``flagged``/``unreproducible`` for the tolerance colouring.
    """

    anchor: str
    title: str
    columns: list[str]
    rows: list[list]
    number: str | None = None
    notes: list[str] = field(default_factory=list)
    cell_classes: list[list[str]] | None = None


@dataclass(frozen=True)
class Text:
    """A paragraph of trusted HTML (written by our code, never from data files)."""

    html: str


@dataclass(frozen=True)
class Section:
    """A report section with its blocks and subsections."""

    anchor: str
    title: str
    blocks: list = field(default_factory=list)
    subsections: list["Section"] = field(default_factory=list)
