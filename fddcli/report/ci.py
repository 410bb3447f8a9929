"""Check and diagnosis results in the formats CI systems read (rendering only).

- ``github``: GitHub Actions workflow commands, one
  ``::error file=F,line=L,col=C,title=CODE::message`` line per issue
  (``::warning`` for warnings), shown as annotations on the line;
- ``junit``: a JUnit XML report (one test case per file or per fault, a
  ``<failure>`` per issue), read by GitLab, Jenkins, Azure and GitHub test views;
- ``sarif``: a SARIF 2.1.0 log (rule ids are fdd's error codes), read by code
  scanning views.

Every function here takes results computed elsewhere and only formats them.
"""
from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Iterable, Sequence

from ..errors import Issue, code_help

#: the formats ``--output-format`` accepts, besides ``text`` and ``json``
CI_FORMATS = ("github", "junit", "sarif")

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
SARIF_VERSION = "2.1.0"


def _escape_data(s: str) -> str:
    # GitHub's workflow-command encoding of a message
    return s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(s: str) -> str:
    # a property value also escapes the separators ':' and ','
    return _escape_data(s).replace(":", "%3A").replace(",", "%2C")


@dataclass(frozen=True)
class Annotation:
    """One CI finding: a level, a title (an error code or a fault name), a message and where."""

    level: str  # "error" or "warning"
    title: str
    message: str
    file: str
    line: int | None = None
    col: int | None = None

    @classmethod
    def from_issue(cls, issue: Issue, file: str) -> "Annotation":
        span = issue.span
        return cls("warning" if issue.severity == "warning" else "error", issue.code, issue.message,
                   span.file if span else file, span.line if span else None, span.col if span else None)


def github(annotations: Iterable[Annotation]) -> str:
    """GitHub Actions workflow commands, one line per annotation."""
    out = []
    for a in annotations:
        props = [f"file={_escape_property(a.file)}"]
        if a.line is not None:
            props.append(f"line={a.line}")
        if a.col is not None:
            props.append(f"col={a.col}")
        props.append(f"title={_escape_property(a.title)}")
        out.append(f"::{a.level} {','.join(props)}::{_escape_data(a.message)}\n")
    return "".join(out)


def _where(a: Annotation) -> str:
    if a.line is None:
        return a.file
    return f"{a.file}:{a.line}:{a.col}" if a.col is not None else f"{a.file}:{a.line}"


def junit(suite: str, cases: Sequence[tuple[str, str, Sequence[Annotation]]]) -> str:
    """A JUnit XML report: one test case per ``(classname, name, failures)``; a failure per error.

    Warnings go to the case's ``system-out`` and do not fail it.
    """
    failed_cases = sum(1 for _, _, anns in cases if any(a.level == "error" for a in anns))
    root = ET.Element("testsuites", name="fdd", tests=str(len(cases)), failures=str(failed_cases))
    ts = ET.SubElement(root, "testsuite", name=suite, tests=str(len(cases)), failures=str(failed_cases),
                       errors="0", skipped="0")
    for classname, name, anns in cases:
        tc = ET.SubElement(ts, "testcase", classname=classname, name=name)
        errors = [a for a in anns if a.level == "error"]
        for a in errors:
            f = ET.SubElement(tc, "failure", type=a.title, message=f"{_where(a)}: {a.message}")
            f.text = f"{_where(a)}: error[{a.title}]: {a.message}"
        warnings = [a for a in anns if a.level == "warning"]
        if warnings:
            ET.SubElement(tc, "system-out").text = "".join(
                f"{_where(a)}: warning[{a.title}]: {a.message}\n" for a in warnings)
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def sarif(annotations: Sequence[Annotation], version: str) -> str:
    """A SARIF 2.1.0 log of the annotations, one result each; rules are fdd's error codes."""
    codes = sorted({a.title for a in annotations})
    rules = [{"id": c, "name": c, "shortDescription": {"text": code_help(c)},
              "help": {"text": code_help(c)}} for c in codes]
    results = []
    for a in annotations:
        region = {}
        if a.line is not None:
            region["startLine"] = a.line
        if a.col is not None:
            region["startColumn"] = a.col
        loc = {"artifactLocation": {"uri": a.file}}
        if region:
            loc["region"] = region
        results.append({"ruleId": a.title, "ruleIndex": codes.index(a.title), "level": a.level,
                        "message": {"text": a.message}, "locations": [{"physicalLocation": loc}]})
    log = {"$schema": SARIF_SCHEMA, "version": SARIF_VERSION,
           "runs": [{"tool": {"driver": {"name": "fdd", "version": version, "rules": rules}},
                     "results": results}]}
    return json.dumps(log, indent=2, allow_nan=False) + "\n"


def diagnosis_annotations(res, failed, diagnoser: str, kind: str, file: str, reading=None) -> dict[str, Annotation]:
    """One annotation per isolated fault (an error when it fails the gate, else a warning), by place.

    ``reading(place)`` is how the verdict names a place (a place of an ambiguity group: "f1 or f2
    (not isolable with these sensors)"); the title keeps the place's name, which CI tools key on.
    """
    failing = {f.name for f in failed}
    out = {}
    for f in res.faults:
        first = "never crossed its threshold" if f.first_time is None else f"first at t = {f.first_time:g}"
        said = reading(f.name) if reading is not None else f.name
        out[f.name] = Annotation(
            "error" if f.name in failing else "warning", f"fault {f.name}",
            f"fault '{said}' isolated by diagnoser '{diagnoser}' ({kind}): degree {f.degree:.3f}, "
            f"peak {f.peak:.3f}, {first}, rank {f.rank}", file)
    return out


def diagnosis_cases(res, annotations: dict[str, Annotation], diagnoser: str):
    """JUnit cases of a diagnosis: one per place with a threshold, failing when its fault fails the gate."""
    return [(f"fdd.diagnose.{diagnoser}", name, [annotations[name]] if name in annotations else [])
            for name, thr in zip(res.place_names, res.thresholds) if thr == thr]  # thr != thr: NaN, no threshold


__all__ = ["diagnosis_annotations", "diagnosis_cases", "Annotation", "CI_FORMATS", "SARIF_SCHEMA", "SARIF_VERSION", "github", "junit", "sarif"]
