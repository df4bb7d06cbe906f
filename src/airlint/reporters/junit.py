"""``--format junit``: a JUnit XML report, one test suite per file and one failure per finding."""

from __future__ import annotations

from typing import TextIO
from xml.etree import ElementTree

from airlint.reporters.result import RunResult


def report(result: RunResult, stream: TextIO, color: bool) -> None:
    suites = ElementTree.Element("testsuites", name="airlint")
    total = failures = 0
    for file_report in result.checked:
        findings = file_report.findings
        suite = ElementTree.SubElement(
            suites,
            "testsuite",
            name=file_report.path,
            tests=str(max(len(findings), 1)),
            failures=str(len(findings)),
            errors="0",
        )
        if not findings:
            ElementTree.SubElement(suite, "testcase", name="airlint", classname=file_report.path)
        for finding in findings:
            case = ElementTree.SubElement(
                suite,
                "testcase",
                name=f"{finding.code} {finding.name}",
                classname=file_report.path,
                file=finding.path,
                line=str(finding.line),
            )
            failure = ElementTree.SubElement(
                case, "failure", message=finding.message, type=finding.severity.label
            )
            failure.text = (
                f"{finding.path}:{finding.line}:{finding.column}: {finding.code} {finding.message}"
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
            case = ElementTree.SubElement(suite, "testcase", name=message, classname="airlint")
            ElementTree.SubElement(case, "error", message=message)
    suites.set("tests", str(total + len(result.errors)))
    suites.set("failures", str(failures))
    suites.set("errors", str(len(result.errors)))
    ElementTree.indent(suites)
    stream.write('<?xml version="1.0" encoding="UTF-8"?>\n')
    stream.write(ElementTree.tostring(suites, encoding="unicode") + "\n")
