"""``--format junit``: a JUnit XML report, one test suite per file and one failure per finding."""

from __future__ import annotations

import re
from typing import TextIO
from xml.etree import ElementTree

from airlint.findings import Severity
from airlint.reporters.base import Reporter, escape_path
from airlint.rules.linting import FileReport

_NOT_XML = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_text(text: str) -> str:
    """``text`` with what XML 1.0 cannot hold (control characters, lone surrogates from
    non-UTF-8 paths, U+FFFE/U+FFFF) escaped as ``%XX``, so the report stays well-formed."""
    return _NOT_XML.sub(lambda match: escape_path(match.group(), percent=False), text)


class JunitReporter(Reporter):
    """One test suite per file, one test case per finding. A warning or error is a failure;
    an info finding is a passing case with its message as output: harmless or style by
    definition, it fails no run by default and should not turn a CI dashboard red."""

    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.suites = ElementTree.Element("testsuites", name="airlint")  # one document
        self.total = self.failures = 0

    def file(self, report: FileReport) -> None:
        findings = report.findings
        failed = sum(1 for finding in findings if finding.severity > Severity.INFO)
        suite = ElementTree.SubElement(
            self.suites,
            "testsuite",
            name=xml_text(escape_path(report.path)),
            tests=str(max(len(findings), 1)),
            failures=str(failed),
            errors="0",
        )
        if not findings:
            ElementTree.SubElement(
                suite, "testcase", name="airlint", classname=xml_text(escape_path(report.path))
            )
        for finding in findings:
            case = ElementTree.SubElement(
                suite,
                "testcase",
                name=f"{finding.code} {finding.name}",
                classname=xml_text(escape_path(report.path)),
                file=xml_text(escape_path(finding.path)),
                line=str(finding.line),
            )
            text = xml_text(
                f"{escape_path(finding.path)}:{finding.line}:{finding.column}: "
                f"{finding.code} {finding.message}"
            )
            if finding.severity == Severity.INFO:
                ElementTree.SubElement(case, "system-out").text = text
                continue
            failure = ElementTree.SubElement(
                case, "failure", message=xml_text(finding.message), type=finding.severity.label
            )
            failure.text = text
        self.total += max(len(findings), 1)
        self.failures += failed

    def finish(self, errors: list[str]) -> None:
        suites = self.suites
        if errors:
            suite = ElementTree.SubElement(
                suites,
                "testsuite",
                name="unreadable paths",
                tests=str(len(errors)),
                failures="0",
                errors=str(len(errors)),
            )
            for message in errors:
                shown = xml_text(escape_path(message, percent=False))
                case = ElementTree.SubElement(suite, "testcase", name=shown, classname="airlint")
                ElementTree.SubElement(case, "error", message=shown)
        suites.set("tests", str(self.total + len(errors)))
        suites.set("failures", str(self.failures))
        suites.set("errors", str(len(errors)))
        ElementTree.indent(suites)
        self.stream.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        self.stream.write(ElementTree.tostring(suites, encoding="unicode") + "\n")
