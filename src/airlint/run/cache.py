"""A cache of ``check`` results keyed by content, options and airlint itself.

An entry is found again only for the same bytes, the same reported path, the same options
(enabled rules, severities, declared layout, normalization, Paparazzi root, named or found) and
the same airlint (its version and the size and modification time of each of its modules). Files
with an ``<include>`` are never cached, because what they include can change without them.
Entries live in ``.airlint_cache/`` under the current folder (or ``AIRLINT_CACHE_DIR``), one
small JSON file each, written atomically; a damaged entry is ignored.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

from airlint import __version__
from airlint.findings import Edit, Finding, Fix, Severity
from airlint.fixes.writer import write_atomic
from airlint.rules.base import LintOptions, load_all
from airlint.rules.engine import FileReport
from airlint.source.scanner import Source

CACHE_DIR_NAME = ".airlint_cache"
_FORMAT = "1"


def cache_dir() -> Path:
    return Path(os.environ.get("AIRLINT_CACHE_DIR") or CACHE_DIR_NAME)


class Cache:
    """Look up and store the reports of one run."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self._code = _code_fingerprint()

    def key(self, data: bytes, path: str, options: LintOptions) -> str | None:
        """The entry's key, or None when the file must not be cached."""
        if b"<include" in data:
            return None

        digest = hashlib.sha256()
        for part in (
            _FORMAT,
            self._code,
            path,
            repr(options.geometry),
            repr(sorted((code, level.label) for code, level in options.severities.items())),
            ",".join(code for code in load_all() if options.enabled(code)),
            repr((options.normalization, options.paparazzi_home, options.named)),
        ):
            digest.update(part.encode("utf-8", "surrogateescape") + b"\0")
        digest.update(data)
        return digest.hexdigest()

    def get(self, key: str, data: bytes) -> FileReport | None:
        try:
            entry = json.loads((self.folder / key[:2] / f"{key}.json").read_text("utf-8"))
            findings = [_finding(item) for item in entry["findings"]]
            return FileReport(entry["path"], findings, entry["skipped"], source=Source(data))
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def put(self, key: str, report: FileReport) -> None:
        entry = {
            "path": report.path,
            "skipped": report.skipped,
            "findings": [_finding_entry(finding) for finding in report.findings],
        }
        folder = self.folder / key[:2]
        try:
            folder.mkdir(parents=True, exist_ok=True)
            _mark(self.folder)
            write_atomic(str(folder / f"{key}.json"), json.dumps(entry).encode(), durable=False)
        except OSError:
            pass  # a cache that cannot be written only costs time


def _mark(folder: Path) -> None:
    """Tag the folder as a cache (backup tools skip it) and keep it out of git."""
    tag = folder / "CACHEDIR.TAG"
    if not tag.exists():
        tag.write_text("Signature: 8a477f597d28d172789f06886806bc55\n# airlint's result cache\n")
        (folder / ".gitignore").write_text("*\n")


def _code_fingerprint() -> str:
    package = Path(__file__).resolve().parent
    digest = hashlib.sha256(__version__.encode())
    for module in sorted(package.rglob("*.py")):
        stat = module.stat()
        digest.update(f"{module.relative_to(package)}:{stat.st_size}:{stat.st_mtime_ns}".encode())
    return digest.hexdigest()


def _finding_entry(finding: Finding) -> dict[str, Any]:
    fix = finding.fix
    return {
        **{name: getattr(finding, name) for name in _FINDING_FIELDS},
        "severity": finding.severity.label,
        "fix": None
        if fix is None
        else {
            "applicability": fix.applicability,
            "message": fix.message,
            "edits": [[e.start, e.end, e.content.hex()] for e in fix.edits],
        },
    }


def _finding(entry: dict[str, Any]) -> Finding:
    fix = entry["fix"]
    return Finding(
        **{name: entry[name] for name in _FINDING_FIELDS},
        severity=Severity.parse(entry["severity"]),
        fix=None
        if fix is None
        else Fix(
            fix["applicability"],
            fix["message"],
            tuple(Edit(start, end, bytes.fromhex(content)) for start, end, content in fix["edits"]),
        ),
    )


_FINDING_FIELDS = (
    "path", "code", "name", "message", "start", "end", "line", "column", "end_line", "end_column",
)  # fmt: skip
