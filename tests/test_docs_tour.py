"""README.md and docs/workflows/*.md run verbatim: every console block, in order, in a copy of the repository.

A console block holds commands (``$ ``, continued by a trailing ``\\``) and
what each prints: its lines must appear in the command's stdout followed by
its stderr, as printed off a terminal (``...`` skips lines), the numbers in
them to the relative tolerance of ``tolerance.RTOL`` (docs/reproducibility.md:
another machine's BLAS kernels move an adaptive solve's last digits) and
every other character exactly, but for the width of column gaps.  A command exits
0 unless it ends in a ``# exit N`` comment (1 where finding a fault is the
point).  Every file a command reads is shipped or made by an earlier command
of the same page: the copy holds only what the repository ships.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from tolerance import lines_match

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", REPO / "docs" / "structure.md", REPO / "docs" / "des.md",
         *sorted((REPO / "docs" / "workflows").glob("*.md"))]
CONSOLE = re.compile(r"^```console\n(.*?)^```", re.S | re.M)
EXIT = re.compile(r"#\s*exit (\d+)\b")
#: what a fresh clone has besides the package (tests, benchmarks and git are left out of the copy)
SHIPPED = ("fddcli", "specs", "data", "docs", "man", "README.md", "pyproject.toml")


@dataclass
class Command:
    """One ``$`` command of a console block and the output lines shown under it."""

    text: str
    line: int
    shown: list[str] = field(default_factory=list)

    @property
    def exit(self) -> int:
        m = EXIT.search(self.text.rsplit("\n", 1)[-1])
        return int(m.group(1)) if m else 0


def parse_blocks(markdown: str) -> list[list[Command]]:
    """The console blocks of a page, each a list of commands with their shown output."""
    blocks = []
    for m in CONSOLE.finditer(markdown):
        first = markdown[: m.start(1)].count("\n") + 1
        cmds: list[Command] = []
        cont = False
        for k, line in enumerate(m.group(1).splitlines()):
            if cont:
                cmds[-1].text += "\n" + line
                cont = line.endswith("\\")
            elif line.startswith("$ "):
                cmds.append(Command(line[2:], first + k))
                cont = line.endswith("\\")
            elif cmds:
                cmds[-1].shown.append(line.rstrip())
            else:
                raise AssertionError(f"line {first + k}: a console block starts with a '$ ' command")
        blocks.append(cmds)
    return blocks


def copy_repo(repo: Path, tmp: Path) -> tuple[Path, dict]:
    """A copy of what the repository ships, and an environment whose ``fdd`` runs the copy."""
    root = tmp / "fdd"
    root.mkdir()
    for name in SHIPPED:
        src = repo / name
        if src.is_dir():
            shutil.copytree(src, root / name, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.is_file():
            shutil.copy(src, root / name)
    bindir = tmp / "bin"
    bindir.mkdir()
    (bindir / "fdd").write_text(f'#!/bin/sh\nexec "{sys.executable}" -m fddcli "$@"\n')
    (bindir / "fdd").chmod(0o755)
    env = {**os.environ, "PATH": f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}", "PYTHONPATH": str(root),
           "NO_COLOR": "1", "COLUMNS": "80", "TERM": "dumb"}
    return root, env


def run_command(cmd: Command, root: Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-o", "pipefail", "-c", cmd.text], cwd=root, env=env, capture_output=True,
                          text=True, timeout=300)


def shown_mismatch(shown: list[str], printed: list[str]) -> str | None:
    """Why ``shown`` (chunks separated by ``...``) is not in ``printed`` in order, or None."""
    chunks, cur = [], []
    for line in shown:
        if line.strip() == "...":
            chunks.append(cur)
            cur = []
        else:
            cur.append(line)
    chunks.append(cur)
    printed = [line.rstrip() for line in printed]
    at = 0
    for chunk in (c for c in chunks if c):
        n = len(chunk)
        hit = next((i for i in range(at, len(printed) - n + 1)
                    if all(map(lines_match, chunk, printed[i:i + n]))), None)
        if hit is None:
            return f"not printed (after line {at}): {chunk[0]!r}"
        at = hit + n
    return None


def test_the_pages_exist_and_every_runnable_block_is_a_console_block():
    assert [p.name for p in PAGES] == ["README.md", "structure.md", "des.md", "cstr.md", "dc-motor.md", "decentralised-diagnosis.md", "diagnoser-from-rules.md",
                                       "extract-rules.md", "matlab-fis.md",
                                       "pca-monitoring.md", "tuning.md"]
    for page in PAGES:
        text = page.read_text()
        assert parse_blocks(text), f"{page.name} has no console block"
        # an sh block is an instruction that is not run here; only the README's install lines may be one
        others = re.findall(r"^```(?:sh|bash|shell)\n(.*?)^```", text, re.S | re.M)
        assert all("pip install" in b for b in others), f"{page.name}: make its sh blocks console blocks"


def test_shown_output_matching():
    printed = ["a", "b", "c", "d"]
    assert shown_mismatch(["a", "b"], printed) is None
    assert shown_mismatch(["b", "...", "d"], printed) is None
    assert shown_mismatch(["a", "c"], printed) == "not printed (after line 0): 'a'"
    assert shown_mismatch(["c", "...", "a"], printed) == "not printed (after line 3): 'a'"
    # numbers to the tolerance (the other machine's last digits), text exactly
    numbers = ["0.03,1,1,0,0.7740677966101694,0.22593220338983053", "1     motor    0.672   0.800  2.38833"]
    assert shown_mismatch(["0.03,1,1,0,0.7740677966101694,0.2259322033898305", "1     motor    0.673   0.800  2.38833"],
                          numbers) is None
    assert shown_mismatch(["1 motor 0.673 0.800 2.38833"], numbers) is None
    assert shown_mismatch(["1     motor    0.675   0.800  2.38833"], numbers) is not None
    assert shown_mismatch(["1     motors   0.672   0.800  2.38833"], numbers) is not None


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.stem)
def test_every_console_block_runs_verbatim(page, tmp_path):
    root, env = copy_repo(REPO, tmp_path)
    problems = []
    for block in parse_blocks(page.read_text()):
        for cmd in block:
            proc = run_command(cmd, root, env)
            where = f"{page.name}:{cmd.line}: $ {cmd.text}"
            if proc.returncode != cmd.exit:
                problems.append(f"{where}\n  exit {proc.returncode}, the page says {cmd.exit}\n{proc.stderr}")
                continue
            why = shown_mismatch(cmd.shown, proc.stdout.splitlines() + proc.stderr.splitlines())
            if why:
                problems.append(f"{where}\n  {why}\n--- printed:\n{proc.stdout[:2000]}{proc.stderr[:2000]}")
    assert not problems, "\n".join(problems)
