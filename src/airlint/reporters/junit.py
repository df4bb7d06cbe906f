"""``--format junit``: a JUnit XML report, one test suite per file and one failure per finding."""

from __future__ import annotations

import re
from typing import TextIO
from xml.etree import ElementTree

from airlint.reporters.base import escape_path
from airlint.reporters.result import RunResult

_NOT_XML = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_text(text: str) -> str:
    """``text`` with what XML 1.0 cannot hold (control characters, lone surrogates from
    non-UTF-8 paths, U+FFFE/U+FFFF) escaped as ``%XX``, so the report stays well-formed."""
    return _NOT_XML.sub(lambda match: escape_path(match.group(), percent=False), text)


def report(result: RunResult, stream: TextIO, color: bool) -> None:
    suites = ElementTree.Element("testsuites", name="airlint")
    total = failures = 0
    for file_report in result.checked:
        findings = file_report.findings
        suite = ElementTree.SubElement(
            suites,
            "testsuite",
            name=xml_text(escape_path(file_report.path)),
            tests=str(max(len(findings), 1)),
            failures=str(len(findings)),
            errors="0",
        )
        if not findings:
            ElementTree.SubElement(
                suite, "testcase", name="airlint", classname=xml_text(escape_path(file_report.path))
            )
        for finding in findings:
            case = ElementTree.SubElement(
                suite,
                "testcase",
                name=f"{finding.code} {finding.name}",
                classname=xml_text(escape_path(file_report.path)),
                file=xml_text(escape_path(finding.path)),
                line=str(finding.line),
            )
            failure = ElementTree.SubElement(
                case, "failure", message=xml_text(finding.message), type=finding.severity.label
            )
            failure.text = xml_text(
                f"{escape_path(finding.path)}:{finding.line}:{finding.column}: "
                f"{finding.code} {finding.message}"
            )
        total += max(len(findings), 1)
        failures += len(findings)
    if result.errors:
        suite = ElementTree.SubElement(
            suites,
            "testsuite",
            name="unreadable paths",
            tests=str(len(result.errors)),
            failures="0",
            errors=str(len(result.errors)),
        )
        for message in result.errors:
            shown = xml_text(escape_path(message, percent=False))
            case = ElementTree.SubElement(suite, "testcase", name=shown, classname="airlint")
            ElementTree.SubElement(case, "error", message=shown)
    suites.set("tests", str(total + len(result.errors)))
    suites.set("failures", str(failures))
    suites.set("errors", str(len(result.errors)))
    ElementTree.indent(suites)
    stream.write('<?xml version="1.0" encoding="UTF-8"?>\n')
    stream.write(ElementTree.tostring(suites, encoding="unicode") + "\n")
