"""Man pages generated from the typer command tree (HTTPie's approach).

``python -m fddcli.cli.manpage`` writes ``man/man1/fdd.1`` and one
``fdd-<command>.1`` per command and subcommand (``fdd-rules-check.1``);
``--check`` writes nothing and exits 1 when the committed pages differ from
the regenerated ones. The pages depend only on the command tree, the package
version and :data:`fddcli.RELEASE_DATE`, so regeneration is byte-identical on
every machine. ``man/man5`` and ``man/man7`` are written by hand.
"""
from __future__ import annotations

import argparse
import re
import sys
import unicodedata
from dataclasses import dataclass
from pathlib import Path

from .. import RELEASE_DATE, __version__
from ..errors import EXIT_CODE_MEANINGS, ExitCode
from ..resources import man_dir
from .examples import examples

#: the repository's man/ directory (the package is installed editable from the source tree)
MAN_DIR = man_dir()
MANUAL = "fdd manual"
_WS = re.compile(r"\s+")
_PARAGRAPHS = re.compile(r"\n[ \t]*\n")
_SENTENCE = re.compile(r"(.+?[.!?])(?=\s+[A-Z]|$)")


def roff_escape(text: str) -> str:
    """Escape text for a roff text line (not a macro line).

    Backslashes become ``\\e``, every hyphen ``\\-`` (options and commands
    stay copy-pasteable), a non-ASCII character its code point (``\\[u00E9]``
    for an e acute); a leading ``.`` or ``'`` would start a request, so it is
    protected with ``\\&``.
    """
    out = []
    for ch in unicodedata.normalize("NFC", text):
        if ch == "\\":
            out.append("\\e")
        elif ch == "-":
            out.append("\\-")
        elif ord(ch) > 126 or (ord(ch) < 32 and ch != "\t"):
            out.append(f"\\[u{ord(ch):04X}]")
        else:
            out.append(ch)
    s = "".join(out)
    if s.startswith((".", "'")):
        s = "\\&" + s
    return s


#: ASCII renderings of characters a device may lack (NFKD and Greek names cover the rest)
_ASCII = {
    "\u2212": "-", "\u2010": "-", "\u2011": "-", "\u2013": "-", "\u2014": "--", "\u2018": "'",
    "\u2019": "'", "\u201c": "\\(dq", "\u201d": "\\(dq", "\u2026": "...", "\u2192": "->", "\u2190": "<-",
    "\u21d2": "=>", "\u2264": "<=", "\u2265": ">=", "\u2260": "!=", "\u2248": "~", "\u00d7": "x",
    "\u00b7": ".", "\u00b1": "+-", "\u2016": "||", "\u00b0": "deg", "\u221a": "sqrt", "\u2211": "sum",
    "\u2208": "in", "\u221e": "inf", "\u00b5": "u",
}
#: combining marks kept as ASCII (y-hat is "y^"); other accents are dropped (e-acute is "e")
_MARKS = {"\u0302": "^", "\u0303": "~", "\u0304": "_", "\u0307": "'"}
_UNICODE_ESCAPE = re.compile(r"\\\[u([0-9A-F]{4,6})\]")


def _ascii_fallback(ch: str) -> str:
    if ch in _ASCII:
        return _ASCII[ch]
    plain = "".join(_MARKS.get(c, "") if unicodedata.combining(c) else c
                    for c in unicodedata.normalize("NFKD", ch))
    if plain and plain.isascii():
        return roff_escape(plain).replace('"', "\\(dq")
    name = unicodedata.name(ch, "")
    if name.startswith("GREEK "):
        word = name.split()[-1].lower()
        return word.capitalize() if " CAPITAL " in name else word
    return "?"


def _with_fallbacks(page: str) -> str:
    """Give every non-ASCII character a fallback for devices without its glyph.

    ``.if !c`` asks the output device, so a UTF-8 terminal shows the real
    character while PostScript (no glyph for, e.g., U+2016) and ASCII print
    the fallback instead of warning.
    """
    codes = sorted(set(_UNICODE_ESCAPE.findall(page)), key=lambda c: int(c, 16))
    if not codes:
        return page
    head, rest = page.split("\n", 1)
    lines = [f".if !c\\[u{c}] .char \\[u{c}] {_ascii_fallback(chr(int(c, 16)))}" for c in codes]
    return "\n".join([head, *lines, rest])


def _bold(text: str) -> str:
    # \% : never hyphenate an option or command name across lines
    return f"\\%\\fB{roff_escape(text)}\\fR"


def _italic(text: str) -> str:
    return f"\\fI{roff_escape(text)}\\fR"


def _page_ref(name: str, section: int) -> str:
    return f"\\%\\fB{roff_escape(name)}\\fR({section})"


@dataclass(frozen=True)
class Node:
    """One command of the tree: its words after ``fdd``, click command and context."""

    path: tuple[str, ...]
    command: object
    ctx: object

    @property
    def page(self) -> str:
        return "-".join(("fdd",) + self.path)

    @property
    def title(self) -> str:
        return " ".join(("fdd",) + self.path)

    @property
    def is_group(self) -> bool:
        return hasattr(self.command, "commands")


def _context(command, name: str, parent=None):
    from typer import _click

    settings = dict(getattr(command, "context_settings", None) or {})
    return _click.Context(command, info_name=name, parent=parent, **settings)


def command_tree(app=None) -> list[Node]:
    """Every visible command, root first, subcommands sorted by name.

    Parameters
    ----------
    app : typer.Typer, optional
        The application; ``fddcli.cli.app.app`` by default.
    """
    from typer.main import get_command

    if app is None:
        from .app import app, load_commands

        load_commands()
    root = get_command(app)
    nodes: list[Node] = []

    def walk(command, ctx, path):
        nodes.append(Node(path, command, ctx))
        if not hasattr(command, "commands"):
            return
        for name in sorted(command.list_commands(ctx)):
            sub = command.get_command(ctx, name)
            if sub is None or getattr(sub, "hidden", False):
                continue
            walk(sub, _context(sub, name, ctx), path + (name,))

    walk(root, _context(root, "fdd"), ())
    return nodes


def visible_params(node: Node) -> list:
    """The options and arguments of a command as ``--help`` lists them (hidden ones left out)."""
    return [p for p in node.command.get_params(node.ctx) if not getattr(p, "hidden", False)]


def _help_text(command) -> str:
    text = command.help or command.short_help or ""
    return text.split("\f", 1)[0].strip()


def summary(command) -> str:
    """One line for NAME and the command lists: the short help or the help's first sentence."""
    text = command.short_help or _help_text(command)
    first = _WS.sub(" ", _PARAGRAPHS.split(text, 1)[0]).strip()
    # a sentence ends at ". X" with X upper case: "(eq. 4-31)" and "e.g. a" do not end one
    m = _SENTENCE.match(first)
    return (m.group(1) if m else first).rstrip(".") or "(no description)"


def _sentence(text: str) -> str:
    return text if text.endswith((".", "!", "?")) else text + "."


def _paragraphs(text: str) -> list[str]:
    """Help text as roff: filled paragraphs, and indented or ``\\b`` blocks kept verbatim."""
    out = []
    for para in _PARAGRAPHS.split(text.strip()):
        lines = para.split("\n")
        if lines and lines[0].strip() == "\b":
            lines = lines[1:]
            literal = True
        else:
            literal = all(ln.startswith((" ", "\t")) for ln in lines if ln.strip())
        lines = [ln.rstrip() for ln in lines]
        if not any(lines):
            continue
        if literal:
            indent = min(len(ln) - len(ln.lstrip()) for ln in lines if ln.strip())
            body = "\n".join(roff_escape(ln[indent:]) if ln.strip() else "" for ln in lines)
            # an empty line inside .nf would be a blank output line; ".sp" says so explicitly
            body = "\n".join(ln if ln else ".sp" for ln in body.split("\n"))
            out.append(f".PP\n.RS 4\n.nf\n{body}\n.fi\n.RE")
        else:
            out.append(".PP\n" + roff_escape(_WS.sub(" ", para).strip()))
    return out


def _value_name(param, ctx) -> str:
    """The placeholder of an option's value (``FILE``, ``INT``, ``auto|always|never``)."""
    if param.metavar:
        return param.metavar
    label = param.display_type(ctx).strip("<>")
    if "|" in label:
        return label.removeprefix("list[").removesuffix("]")
    label = label.removeprefix("list[").removesuffix("]").split(" ")[0]
    return {"str": "TEXT"}.get(label, label.upper())


def _argument_name(param) -> str:
    return param.metavar or param.name.upper()


def _param_help(param, ctx) -> str:
    """The option's help followed by what ``--help`` appends (default, range, required)."""
    record = param.get_help_record(ctx)
    text = record[1] if record else ""
    base = param.help or ""
    extra = text[len(base):].strip() if text.startswith(base) else ""
    parts = [_WS.sub(" ", base).strip(), extra]
    return " ".join(p for p in parts if p)


def _option_tag(param, ctx) -> str:
    names = ", ".join(_bold(o) for o in sorted(param.opts, key=lambda o: (len(o) > 2, o)))
    if param.secondary_opts:
        names += " / " + ", ".join(_bold(o) for o in param.secondary_opts)
    if not param.is_flag and not getattr(param, "count", False):
        names += " " + _italic(_value_name(param, ctx))
        if param.nargs != 1 or getattr(param, "multiple", False):
            names += "..."
    return names


def _usage(node: Node) -> str:
    words = [_bold("fdd")]
    if node.path:
        words.append("[\\fIGLOBAL\\ OPTIONS\\fR]")
        words.extend(_bold(w) for w in node.path)
    words.append(f"[{_italic('OPTIONS')}]")
    for p in visible_params(node):
        if p.param_type_name != "argument":
            continue
        name = _italic(_argument_name(p))
        name = name if p.required else f"[{name}]"
        words.append(name + ("..." if p.nargs != 1 else ""))
    if node.is_group:
        words.append(f"{_italic('COMMAND')} [{_italic('ARGS')}]...")
    return " ".join(words)


def _examples_section(node: Node) -> str:
    lines = examples(node.path)
    if not lines:
        return ""
    body = "\n".join(roff_escape(line) for line in lines)
    return f".SH EXAMPLES\n.PP\n.RS 4\n.nf\n{body}\n.fi\n.RE"


def _header(node: Node) -> str:
    title = roff_escape(node.page.upper())
    return (f'.TH "{title}" "1" "{RELEASE_DATE}" "fdd {__version__}" "{MANUAL}"\n'
            f".SH NAME\n{roff_escape(node.page)} \\- {roff_escape(summary(node.command))}")


def _exit_codes(codes) -> str:
    rows = [f".TP\n.B {int(c)}\n{roff_escape(EXIT_CODE_MEANINGS[c])}" for c in codes]
    return ".SH EXIT STATUS\n" + "\n".join(rows)


def _options_section(node: Node) -> str:
    arguments = [p for p in visible_params(node) if p.param_type_name == "argument"]
    options = [p for p in visible_params(node) if p.param_type_name == "option"]
    out = []
    if arguments:
        out.append(".SH ARGUMENTS")
        for p in arguments:
            text = _param_help(p, node.ctx) or "(no description)"
            out.append(f".TP\n{_italic(_argument_name(p))}\n{roff_escape(text)}")
    out.append(".SH OPTIONS")
    for p in options:
        text = _param_help(p, node.ctx) or "(no description)"
        out.append(f".TP\n{_option_tag(p, node.ctx)}\n{roff_escape(text)}")
    if node.path:
        out.append(".PP\nThe global options described in " + _page_ref("fdd", 1)
                   + " go before or after the command name.")
    return "\n".join(out)


def _subcommands(node: Node, nodes: list[Node]) -> str:
    depth = len(node.path) + 1
    rows = [f".TP\n{_bold(n.title)}\n{roff_escape(_sentence(summary(n.command)))}\nSee {_page_ref(n.page, 1)}."
            for n in nodes if len(n.path) >= depth and n.path[: len(node.path)] == node.path]
    return ".SH COMMANDS\n" + "\n".join(rows) if rows else ""


def _see_also(refs: list[tuple[str, int]]) -> str:
    seen: list[tuple[str, int]] = []
    for r in refs:
        if r not in seen:
            seen.append(r)
    return ".SH SEE ALSO\n" + ",\n".join(_page_ref(n, s) for n, s in seen)


_OVERVIEW = """\
.PP
Every command reads its data from a file or, given \\fB\\-\\fR, from standard input
(CSV with a header row), and writes results to standard output unless
\\fB\\-o\\fR \\fIFILE\\fR is given; an output file is written atomically and never left
half\\-written.
With \\fB\\-\\-json\\fR a command prints one JSON document (no NaN) on standard output;
\\fBfdd schema\\fR prints its JSON Schema.
Tables, progress bars, warnings and errors go to standard error only.
fdd never prompts.
.PP
Specs (systems, rule bases, diagnosers) are YAML files starting with
\\fBfdd: 1\\fR and \\fBkind:\\fR; see \\fBfdd\\-spec\\fR(5) for the format and
\\fBfdd\\-rules\\fR(7) for the rule notations.
An invalid spec is reported as \\fIFILE\\fR:\\fILINE\\fR:\\fICOL\\fR: error[\\fICODE\\fR]: \\fImessage\\fR,
one line per problem, all problems of a file at once; invalid data as
\\fIFILE\\fR:\\fIROW\\fR: error: \\fImessage\\fR."""

_ENVIRONMENT = """\
.SH ENVIRONMENT
.TP
.B NO_COLOR
When set to a non\\-empty value, tables and messages on standard error are not
coloured (as with \\fB\\-\\-color never\\fR); \\fB\\-\\-color always\\fR overrides it."""

_FILES = """\
.SH FILES
.TP
.I specs/*.yaml
The spec files shipped with fdd (the thesis' plants, rule bases and diagnosers);
every command that takes a spec accepts these paths.
.TP
.I data/*.csv
Example data for the shipped specs.
.TP
.I man/
These manual pages; \\fBpython \\-m fddcli.cli.manpage\\fR regenerates section 1
from the command tree."""


def _root_page(root: Node, nodes: list[Node]) -> str:
    parts = [
        _header(root),
        ".SH SYNOPSIS\n" + _usage(root),
        ".SH DESCRIPTION\n" + "\n".join(_paragraphs(_help_text(root.command))) + "\n" + _OVERVIEW,
        _options_section(root),
        _subcommands(root, nodes),
        _examples_section(root),
        _exit_codes(list(ExitCode)),
        _ENVIRONMENT,
        _FILES,
        _see_also([(n.page, 1) for n in nodes if len(n.path) == 1] + [("fdd-spec", 5), ("fdd-rules", 7)]),
    ]
    return "\n".join(p for p in parts if p) + "\n"


def _command_page(node: Node, nodes: list[Node]) -> str:
    names = {o for p in visible_params(node) if p.param_type_name == "option" for o in p.opts + p.secondary_opts}
    # only a command that can report a fault (and so offers --exit-zero) exits 1
    codes = [c for c in ExitCode if c != ExitCode.FAULT or "--exit-zero" in names]
    parent = ("-".join(("fdd",) + node.path[:-1]), 1)
    refs = [("fdd", 1), parent] + [(n.page, 1) for n in nodes if n.path[:-1] == node.path and n.path]
    refs += [("fdd-spec", 5)]
    if "rules" in node.path or "--rules" in names:
        refs.append(("fdd-rules", 7))
    parts = [
        _header(node),
        ".SH SYNOPSIS\n" + _usage(node),
        ".SH DESCRIPTION\n" + "\n".join(_paragraphs(_help_text(node.command) or summary(node.command))),
        _options_section(node),
        _subcommands(node, nodes) if node.is_group else "",
        _examples_section(node),
        _exit_codes(codes),
        _see_also(refs),
    ]
    return "\n".join(p for p in parts if p) + "\n"


def render_pages(app=None) -> dict[str, str]:
    """All generated pages: path relative to ``man/`` -> roff text.

    Parameters
    ----------
    app : typer.Typer, optional
        The application; ``fddcli.cli.app.app`` by default.
    """
    nodes = command_tree(app)
    pages = {f"man1/{nodes[0].page}.1": _with_fallbacks(_root_page(nodes[0], nodes))}
    for node in nodes[1:]:
        pages[f"man1/{node.page}.1"] = _with_fallbacks(_command_page(node, nodes))
    return pages


def differences(mandir: Path = MAN_DIR, app=None) -> list[str]:
    """Pages under ``mandir/man1`` that are missing, differ from or are not in the generated set."""
    pages = render_pages(app)
    out = []
    for rel, text in pages.items():
        f = mandir / rel
        if not f.is_file() or f.read_bytes() != text.encode("ascii"):
            out.append(rel)
    stale = sorted(f"man1/{f.name}" for f in (mandir / "man1").glob("*.1") if f"man1/{f.name}" not in pages)
    return sorted(out) + stale


def write_pages(mandir: Path = MAN_DIR, app=None) -> list[str]:
    """Write the generated pages, remove stale ones from ``man1``; return what changed."""
    changed = differences(mandir, app)
    pages = render_pages(app)
    (mandir / "man1").mkdir(parents=True, exist_ok=True)
    for rel in changed:
        f = mandir / rel
        if rel in pages:
            f.write_bytes(pages[rel].encode("ascii"))
        else:
            f.unlink()
    return changed


def main(argv: list[str] | None = None) -> int:
    """``python -m fddcli.cli.manpage [--check] [--dir DIR]``."""
    parser = argparse.ArgumentParser(prog="python -m fddcli.cli.manpage",
                                     description="Generate fdd's section-1 man pages from its command tree.")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if a committed page differs from the generated one")
    parser.add_argument("--dir", type=Path, default=MAN_DIR, help=f"the man directory (default: {MAN_DIR})")
    args = parser.parse_args(argv)
    if not (args.dir.parent / "pyproject.toml").is_file() and args.dir == MAN_DIR:
        parser.error(f"'{MAN_DIR}' is not in a source checkout of fdd; pass --dir")
    if args.check:
        stale = differences(args.dir)
        for rel in stale:
            sys.stderr.write(f"{args.dir / rel}: out of date (run python -m fddcli.cli.manpage)\n")
        return 1 if stale else 0
    for rel in write_pages(args.dir):
        sys.stderr.write(f"updated {args.dir / rel}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
