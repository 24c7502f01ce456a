"""The building blocks of the report: sections holding figures, tables and text.

Every part of the report (the thesis's tables and figures, the findings, the corrected
physics, the analyses beyond the thesis) is a function returning :class:`Section` objects;
the page template (``templates/``) renders them. Anchors are stable ids: ``table-3``,
``figure-24``, ``section-findings`` …, so that the table of contents and the tests can find
every thesis table and figure number. The SVG ids inside the figures are made unique by the
page being rendered (:class:`SvgIds`, one counter per page).
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field

from markupsafe import Markup, escape


@dataclass(frozen=True)
class Figure:
    """A figure: inline SVG markup with its thesis number (None for figures of our own).

    ``missing`` (instead of ``svg``) says why the figure is not drawn: not computable, or
    its data were not run.
    """

    anchor: str
    title: str
    svg: str = ""
    caption: str = ""
    number: str | None = None
    missing: str = ""


@dataclass(frozen=True)
class Cell:
    """A table cell: its text, an optional second line (``sub``, e.g. the relative error),
    a CSS class (``ok``/``fail``/``flagged``/``unreproducible``/``missing``/``blank``) and a
    footnote mark (``mark``, shown as a superscript) whose text is in the table's notes."""

    text: str
    sub: str = ""
    css: str = ""
    mark: str = ""


@dataclass(frozen=True)
class Table:
    """A table: column headers, rows, notes below it.

    A row is a list of cells (text, numbers or :class:`Cell`), or a text: a heading row
    across the table (e.g. a printed block's name). ``header_groups`` (optional) is a first
    header row of ``(label, column span)``.
    """

    anchor: str
    title: str
    columns: list[str]
    rows: list[list]
    number: str | None = None
    notes: list[str] = field(default_factory=list)
    header_groups: list[tuple[str, int]] | None = None
    caption: str = ""


@dataclass(frozen=True)
class Text:
    """A paragraph of trusted HTML (written by our code, never from data files)."""

    html: str


def text(template: str, *values) -> Text:
    """A :class:`Text` from trusted HTML ``template`` with ``values`` (any text, e.g. from data
    files) escaped into its ``{}`` placeholders."""
    return Text(str(Markup(template).format(*(escape(str(v)) for v in values))))


@dataclass(frozen=True)
class Section:
    """A report section with its blocks and subsections."""

    anchor: str
    title: str
    blocks: list = field(default_factory=list)
    subsections: list[Section] = field(default_factory=list)


_ID_REFERENCE = re.compile(r'(\bid="|url\(#|href="#)([^")]+)')


class SvgIds:
    """The SVG id prefixes of one page: the page's N-th inlined figure gets ``svgN-``.

    matplotlib names the parts of every figure ``figure_1``, ``patch_1`` …, which would repeat
    when several figures are inline in one page; a page numbers its own figures in the order it
    shows them, so that a rebuilt page is identical whatever was built before it.
    """

    def __init__(self):
        self._numbers = itertools.count(1)

    def inline(self, svg: str) -> str:
        """``svg`` with every id, and every reference to one (``url(#…)``, ``href="#…"``), prefixed
        ``svgN-`` (N: the next number of this page)."""
        number = next(self._numbers)
        return _ID_REFERENCE.sub(lambda m: f"{m.group(1)}svg{number}-{m.group(2)}", svg)
