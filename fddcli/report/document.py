"""A report as plain data (sections of text, tables and figures) and its HTML / Markdown renderings.

The HTML page is one self-contained file: the style sheet is inline, figures
are embedded as base64 PNG or inline SVG, nothing is fetched and no script
runs. The Markdown page refers to image files written beside it. Rendering
happens in memory, so the caller writes nothing until every figure exists.
"""
from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass, field

STYLE = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;max-width:70rem;margin:2rem auto;padding:0 1rem;
color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #bbb;margin-top:2.5rem}
table{border-collapse:collapse;margin:0.8rem 0}th,td{border:1px solid #ccc;padding:0.2rem 0.6rem;text-align:left}
th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums}
figure{margin:1rem 0}figure img,figure svg{max-width:100%;height:auto}figcaption{font-size:0.9rem;color:#555}
.verdict{font-weight:bold;padding:0.3rem 0.6rem;border-radius:4px;display:inline-block}
.reproduced{background:#d8f0d8}.differs{background:#f8e0c0}.not-run{background:#e4e4e4}
.side{display:flex;gap:1.5rem;flex-wrap:wrap}.side>div{flex:1 1 28rem}
code,pre{background:#f6f6f6}pre{padding:0.5rem;overflow-x:auto}
td{overflow-wrap:break-word}table{max-width:100%}
section.lead{background:#f4f7fb;border:1px solid #c8d4e4;border-radius:6px;padding:0.2rem 1rem 0.6rem}
section.lead h2{margin-top:0.6rem}p.headline{font-size:1.1rem;font-weight:600}
p.warning{background:#fff1d6;border-left:4px solid #e0a030;padding:0.3rem 0.6rem}
details{margin:0 0 0.8rem}summary{cursor:pointer;color:#245}
"""


@dataclass
class Table:
    """A table to read: a header and rows of already formatted cells."""

    header: list[str]
    rows: list[list[str]]
    title: str = ""
    fold: int = 0  # HTML shows this many rows and folds the rest under <details> (0: never fold)


@dataclass
class Caveat:
    """A warning a reader must see (shown highlighted, in the verdict section)."""

    text: str


@dataclass
class Figure:
    """A figure to look at: a matplotlib figure, its file stem and a caption."""

    name: str
    caption: str
    figure: object  # matplotlib.figure.Figure
    data: object = None  # what the figure draws, when a test or a caller needs the numbers (a surface grid)


@dataclass
class Links:
    """A sentence followed by links to sections of the same page: ``(label, anchor)`` each."""

    text: str
    targets: list[tuple[str, str]] = field(default_factory=list)


@dataclass
class Section:
    """One part of a report: what one input (or one experiment) shows.

    ``columns`` (optional) holds two lists of blocks shown side by side in
    HTML (the thesis on the left, fdd on the right); a block is a str
    paragraph, a :class:`Table` or a :class:`Figure`.
    """

    title: str
    blocks: list = field(default_factory=list)
    verdict: tuple[str, str] | None = None  # (status, one line): status in reproduced / differs / not-run
    columns: tuple[list, list] | None = None
    anchor: str = ""
    lead: bool = False  # the verdict: rendered first, before the table of contents, its first block the headline
    items: list = field(default_factory=list)  # fdd reproduce: its Items (name, thesis, fdd, verdict)


@dataclass
class Report:
    title: str
    intro: list[str] = field(default_factory=list)
    sections: list[Section] = field(default_factory=list)


def slug(text: str) -> str:
    """A file-name and anchor friendly form of ``text``."""
    s = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return s or "figure"


def _figures(report: Report):
    for section in report.sections:
        for blocks in (section.blocks, *(section.columns or ())):
            yield from (b for b in blocks if isinstance(b, Figure))


def encode_figures(report: Report, fmt: str = "png") -> dict[int, tuple[str, bytes]]:
    """Render every figure once: ``id(figure) -> (unique file name, bytes)``."""
    from .plots import encode

    out: dict[int, tuple[str, bytes]] = {}
    used: set[str] = set()
    for fig in _figures(report):
        stem, k = slug(fig.name), 2
        name = stem
        while name in used:
            name, k = f"{stem}-{k}", k + 1
        used.add(name)
        out[id(fig)] = (f"{name}.{fmt}", encode(fig.figure, fmt))
    return out


def _cell(text: str) -> str:
    cls = ' class="num"' if re.fullmatch(r"[-+]?[0-9.]+(e[-+]?[0-9]+)?( ?%)?", text.strip()) else ""
    return f"<td{cls}>{html.escape(text)}</td>"


def _html_table(t: Table) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in t.header)
    shown = t.rows[:t.fold] if 0 < t.fold < len(t.rows) - 1 else t.rows

    def body(rows):
        return "".join("<tr>" + "".join(_cell(c) for c in row) + "</tr>" for row in rows)

    cap = f"<caption>{html.escape(t.title)}</caption>" if t.title else ""
    out = f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body(shown)}</tbody></table>"
    if len(shown) < len(t.rows):  # the rest folded: no script, the browser opens <details> itself
        rest = t.rows[len(shown):]
        out += (f'<details><summary>{len(rest)} more rows ({len(t.rows)} in all)</summary>'
                f"<table><thead><tr>{head}</tr></thead><tbody>{body(rest)}</tbody></table></details>")
    return out


def _html_block(block, figs, fmt: str) -> str:
    if isinstance(block, Table):
        return _html_table(block)
    if isinstance(block, Figure):
        name, data = figs[id(block)]
        if fmt == "svg":
            text = data.decode("utf-8")
            img = text[max(text.find("<svg"), 0):]
        else:
            img = (f'<img alt="{html.escape(block.caption)}" '
                   f'src="data:image/png;base64,{base64.b64encode(data).decode("ascii")}"/>')
        return f"<figure>{img}<figcaption>{html.escape(block.caption)}</figcaption></figure>"
    if isinstance(block, Caveat):
        return f'<p class="warning">warning: {html.escape(block.text)}</p>'
    if isinstance(block, Links):
        links = ", ".join(f'<a href="#{html.escape(a)}">{html.escape(label)}</a>' for label, a in block.targets)
        return f"<p>{html.escape(block.text)} {links}</p>"
    return f"<p>{html.escape(str(block))}</p>"


def to_html(report: Report, fmt: str = "png") -> str:
    """The report as one self-contained HTML page (figures embedded as ``fmt``: png or svg)."""
    figs = encode_figures(report, fmt)
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8"/>',
             f"<title>{html.escape(report.title)}</title><style>{STYLE}</style></head><body>",
             f"<h1>{html.escape(report.title)}</h1>"]
    lead = [s for s in report.sections if s.lead]
    rest = [s for s in report.sections if not s.lead]
    for s in lead:
        parts.append(f'<section id="{s.anchor or slug(s.title)}" class="lead"><h2>{html.escape(s.title)}</h2>')
        head, *blocks = s.blocks or [""]
        parts.append(f'<p class="headline">{html.escape(str(head))}</p>')
        parts += [_html_block(b, figs, fmt) for b in blocks]
        parts.append("</section>")
    parts += [f"<p>{html.escape(p)}</p>" for p in report.intro]
    if len(rest) > 1:
        parts.append("<ul>" + "".join(
            f'<li><a href="#{s.anchor or slug(s.title)}">{html.escape(s.title)}</a>'
            + (f" — {html.escape(s.verdict[0])}" if s.verdict else "") + "</li>" for s in rest) + "</ul>")
    for s in rest:
        parts.append(f'<section id="{s.anchor or slug(s.title)}"><h2>{html.escape(s.title)}</h2>')
        if s.verdict:
            status, line = s.verdict
            parts.append(f'<p class="verdict {slug(status)}">{html.escape(status)}: {html.escape(line)}</p>')
        parts += [_html_block(b, figs, fmt) for b in s.blocks]
        if s.columns:
            left, right = s.columns
            parts.append('<div class="side"><div><h3>thesis</h3>'
                         + "".join(_html_block(b, figs, fmt) for b in left)
                         + "</div><div><h3>fdd</h3>" + "".join(_html_block(b, figs, fmt) for b in right)
                         + "</div></div>")
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _md_escape(text: str) -> str:
    return text.replace("|", "\\|")


def _md_table(t: Table) -> str:
    lines = [f"*{t.title}*", ""] if t.title else []
    lines.append("| " + " | ".join(_md_escape(h) for h in t.header) + " |")
    lines.append("|" + "---|" * len(t.header))
    lines += ["| " + " | ".join(_md_escape(c) for c in row) + " |" for row in t.rows]
    return "\n".join(lines)


def _md_block(block, figs, image_dir: str | None) -> str:
    if isinstance(block, Table):
        return _md_table(block)
    if isinstance(block, Figure):
        if image_dir is None:
            return f"*Figure: {block.caption}* (in the HTML page)"
        name, _ = figs[id(block)]
        return f"![{block.caption}]({image_dir}/{name})\n\n*{block.caption}*"
    if isinstance(block, Caveat):
        return f"> **warning:** {block.text}"
    if isinstance(block, Links):
        return block.text + " " + ", ".join(f"[{label}](#{a})" for label, a in block.targets)
    return str(block)


def to_markdown(report: Report, image_dir: str | None, fmt: str = "png") -> tuple[str, dict[str, bytes]]:
    """The report as Markdown and the images it refers to (``image_dir/name -> bytes``).

    With ``image_dir`` None the figures are left out (each replaced by its caption).
    """
    figs = encode_figures(report, fmt) if image_dir is not None else {}
    out = [f"# {report.title}", ""]
    for s in [s for s in report.sections if s.lead]:
        out += [f"## {s.title}", ""]
        head, *blocks = s.blocks or [""]
        out += [f"**{head}**", ""]
        for b in blocks:
            out += [_md_block(b, figs, image_dir), ""]
    for p in report.intro:
        out += [p, ""]
    linked = {a for s in report.sections for b in s.blocks if isinstance(b, Links) for _, a in b.targets}
    for s in [s for s in report.sections if not s.lead]:
        if (s.anchor or slug(s.title)) in linked:
            out += [f'<a id="{s.anchor or slug(s.title)}"></a>', ""]
        out += [f"## {s.title}", ""]
        if s.verdict:
            out += [f"**{s.verdict[0]}**: {s.verdict[1]}", ""]
        for b in s.blocks:
            out += [_md_block(b, figs, image_dir), ""]
        if s.columns:
            for head, col in zip(("Thesis", "fdd"), s.columns):
                if col:
                    out += [f"**{head}**", ""]
                    for b in col:
                        out += [_md_block(b, figs, image_dir), ""]
    images = {f"{image_dir}/{name}": data for name, data in figs.values()}
    return "\n".join(out).rstrip() + "\n", images
