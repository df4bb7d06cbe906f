"""A cache of ``check`` results keyed by content, options and airlint itself.

An entry is found again only for the same bytes, the same reported path, the same options
(enabled rules, severities, declared layout, normalization, Paparazzi root, named or found) and
the same airlint (its version and the size and modification time of each of its modules). For
an airframe with ``<include>``s, the entry also records what following them saw (the Paparazzi
root, where each ``href`` led, the SHA-256 of each file read): it is used only while a walk would
see the same, so an edited, added, removed or re-pointed include is linted again.
Entries live in ``.airlint_cache/`` under the current folder (or ``AIRLINT_CACHE_DIR``), one
small JSON file each, written atomically.

A repository cannot plant results: each entry carries an HMAC-SHA256, over its key and its
body, under a secret key kept outside any repository (``airlint/cache-key`` in
``$XDG_CACHE_HOME``, else ``~/.cache``, created 0600 on first use). An entry whose HMAC or any
field's type or range is wrong is ignored (the file is linted again). The cache folder is used
only when airlint created it (or it is an empty folder of the user's), is a real folder (not a
symlink) owned by the user, and carries airlint's ``CACHEDIR.TAG``; otherwise the run goes
without cache and says so once on standard error. airlint never writes a file in a folder it
did not create, and never follows a symlink for it.
"""

from __future__ import annotations

import errno
import hashlib
import hmac
import json
import os
import re
import stat
from contextlib import suppress
from pathlib import Path
from typing import Any

from airlint import __version__
from airlint.findings import Edit, Finding, Fix, Severity
from airlint.fixes.writer import TEMP_MARKER, write_atomic
from airlint.model.includes import Home, IncludeTrace, Look, Resolution, walk_unchanged
from airlint.rules.base import LintOptions, rule_codes
from airlint.rules.file.facts import KNOWN_NOTES, dtd_identity
from airlint.rules.linting import FileReport
from airlint.rules.nps.shared import NPS_UNCHECKED, model_identity
from airlint.source.text import Source

CACHE_DIR_NAME = ".airlint_cache"
_FORMAT = "4"
TAG = "Signature: 8a477f597d28d172789f06886806bc55\n# airlint's result cache\n"
KEY_BYTES = 32


def cache_dir() -> Path:
    return Path(os.environ.get("AIRLINT_CACHE_DIR") or CACHE_DIR_NAME)


def key_file() -> Path:
    """Where the cache's secret key lives: outside any repository, in the user's cache."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "airlint" / "cache-key"


class Cache:
    """Look up and store the reports of one run.

    ``refused`` says why the cache is not used in this run (empty when it is); then
    :meth:`key` is always None and nothing is read or written.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self._code = _code_fingerprint()
        self.refused = ""
        self._secret = b""
        try:
            self._secret = _secret_key(key_file())
            _prepare(folder)
        except _Refused as refusal:
            self.refused = str(refusal)

    def key(self, data: bytes, path: str, options: LintOptions) -> str | None:
        """The entry's key, or None when the file must not be cached."""
        if self.refused:
            return None
        dtd = dtd_identity(path, data, options.paparazzi_home)
        if dtd is None:
            return None

        digest = hashlib.sha256()
        for part in (
            _FORMAT,
            self._code,
            path,
            repr(options.geometry),
            repr(sorted((code, level.label) for code, level in options.severities.items())),
            ",".join(code for code in rule_codes() if options.enabled(code)),
            repr((options.normalization, options.paparazzi_home, options.named)),
            dtd,
            model_identity(path, data, options.paparazzi_home),
        ):
            digest.update(part.encode("utf-8", "surrogateescape") + b"\0")
        digest.update(data)
        return digest.hexdigest()

    def _mac(self, key: str, body: bytes) -> str:
        return hmac.new(self._secret, key.encode() + b"\0" + body, hashlib.sha256).hexdigest()

    def get(
        self, key: str, data: bytes, path: str | None = None, paparazzi_home: str | None = None
    ) -> FileReport | None:
        """The stored report, or None when there is none, it is not exactly what airlint wrote
        for this key (a forged, edited or damaged entry), or its includes would now be found
        elsewhere or hold other bytes (``paparazzi_home`` as configured for the file)."""
        try:
            raw = _read_entry(self.folder / key[:2] / f"{key}.json")
            mac, _, body = raw.partition(b"\n")
            if not hmac.compare_digest(mac, self._mac(key, body).encode()):
                return None
            entry = json.loads(body.decode("utf-8"))
            report = _report(entry, data, path)
        except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError):
            return None
        trace = report.include_trace
        if trace is not None and not walk_unchanged(trace, report.path, paparazzi_home):
            return None
        return report

    def put(self, key: str, report: FileReport) -> None:
        entry = {
            "path": report.path,
            "skipped": report.skipped,
            "findings": [_finding_entry(finding) for finding in report.findings],
            "notes": sorted(report.notes),
            "includes": _trace_entry(report.include_trace),
        }
        body = json.dumps(entry).encode()
        folder = self.folder / key[:2]
        made = False
        try:
            with suppress(FileExistsError):
                os.mkdir(folder, 0o700)
                made = True
            if not _own_folder(folder):
                return
            data = self._mac(key, body).encode() + b"\n" + body
            write_atomic(str(folder / f"{key}.json"), data, durable=False)
        except OSError:  # a cache that cannot be written only costs time; leave nothing behind
            if made:
                with suppress(OSError):
                    os.rmdir(folder)


class _Refused(Exception):
    """The cache cannot be used safely in this run; the text says why."""


def _own_folder(path: Path) -> bool:
    """A real folder (not a symlink) owned by this user."""
    try:
        status = os.lstat(path)
    except OSError:
        return False
    return stat.S_ISDIR(status.st_mode) and _mine(status)


def _mine(status: os.stat_result) -> bool:
    return not hasattr(os, "getuid") or status.st_uid == os.getuid()


def _prepare(folder: Path) -> None:
    """Make ``folder`` the cache: create it fresh (0700), or accept it when it is a real
    folder of this user's that airlint tagged (or an empty one, then tagged); raises
    :class:`_Refused` otherwise. Markers are written atomically, so a full disk leaves none
    half written; a missing, empty or cut one (as older versions left) is repaired."""
    try:
        os.mkdir(folder, 0o700)
        fresh = True
    except FileExistsError:
        fresh = False
    except OSError as error:
        raise _Refused(f"cannot create {folder}: {error.strerror or error}") from None
    try:
        status = os.lstat(folder)
    except OSError as error:
        raise _Refused(f"{folder}: {error.strerror or error}") from None
    if stat.S_ISLNK(status.st_mode):
        raise _Refused(f"{folder} is a symlink, which airlint does not follow for its cache")
    if not stat.S_ISDIR(status.st_mode) or not _mine(status):
        raise _Refused(f"{folder} is not a folder of this user's")
    tag = folder / "CACHEDIR.TAG"
    if not fresh and _read_small(tag) != TAG.encode() and not _damaged_cache(folder, status):
        raise _Refused(
            f"{folder} already exists and is not airlint's cache (no CACHEDIR.TAG of "
            "airlint's); airlint writes only into a cache folder it made"
        )
    try:
        if _read_small(tag) != TAG.encode():
            write_atomic(str(tag), TAG.encode(), durable=False)
        if _read_small(folder / ".gitignore") != b"*\n":
            write_atomic(str(folder / ".gitignore"), b"*\n", durable=False)
    except OSError as error:
        raise _Refused(f"cannot write in {folder}: {error.strerror or error}") from None


def _damaged_cache(folder: Path, status: os.stat_result) -> bool:
    """Whether ``folder`` (without airlint's tag) may still be made the cache: it is empty, or
    it is what airlint leaves when a marker could not be written whole (a private folder that
    holds only a tag and a ``.gitignore`` cut short, entry folders and temporary files)."""
    try:
        names = os.listdir(folder)
    except OSError:
        return False
    if not names:
        return True
    if stat.S_IMODE(status.st_mode) & 0o077:
        return False  # airlint makes its cache folder 0700
    markers = {"CACHEDIR.TAG": TAG.encode(), ".gitignore": b"*\n"}
    for name in names:
        if name in markers:
            content = _read_small(folder / name)
            if content is None or not markers[name].startswith(content):
                return False
        elif not (_ENTRY_FOLDER_RE.fullmatch(name) or TEMP_MARKER in name):
            return False
    return True


_ENTRY_FOLDER_RE = re.compile(r"[0-9a-f]{2}")


def _read_small(path: Path, limit: int = 4096) -> bytes | None:
    """The bytes of a small regular file, not through a symlink; None otherwise."""
    try:
        return _read_entry(path, limit)
    except OSError:
        return None


def _read_entry(path: Path, limit: int = 16 * 1024 * 1024) -> bytes:
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
    with os.fdopen(fd, "rb") as handle:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise OSError(errno.EINVAL, "not a regular file")
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise OSError(errno.EFBIG, "too big")
    return data


def _secret_key(path: Path) -> bytes:
    """The cache's secret key, created on first use (0600, in a 0700 folder)."""
    try:
        key = _read_entry(path, KEY_BYTES)
    except FileNotFoundError:
        key = b""
    except OSError as error:
        raise _Refused(f"cannot read the cache key {path}: {error.strerror or error}") from None
    if len(key) == KEY_BYTES:
        return key
    try:
        path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        import secrets  # noqa: PLC0415 (once per machine)

        key = secrets.token_bytes(KEY_BYTES)
        write_atomic(str(path), key, mode=0o600)
    except OSError as error:
        raise _Refused(f"cannot create the cache key {path}: {error.strerror or error}") from None
    return key


def code_modules() -> tuple[Path, list[Path]]:
    """The airlint package's folder and every module in it, whose findings a cache entry holds."""
    package = Path(__file__).resolve().parents[1]  # airlint, not airlint.run
    return package, sorted(package.rglob("*.py"))


def _code_fingerprint() -> str:
    package, modules = code_modules()
    digest = hashlib.sha256(__version__.encode())
    for module in modules:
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


def _report(entry: Any, data: bytes, path: str | None) -> FileReport:
    """The report an entry holds; ValueError unless every field has its type and range."""
    _expect(
        isinstance(entry, dict)
        and set(entry) == {"path", "skipped", "findings", "notes", "includes"}
    )
    _expect(isinstance(entry["path"], str) and (path is None or entry["path"] == path))
    _expect(isinstance(entry["skipped"], bool) and isinstance(entry["findings"], list))
    notes = entry["notes"]
    _expect(
        isinstance(notes, list) and all(note in KNOWN_NOTES | {NPS_UNCHECKED} for note in notes)
    )
    findings = [_finding(item, entry["path"], len(data)) for item in entry["findings"]]
    return FileReport(
        entry["path"],
        findings,
        entry["skipped"],
        source=Source(data),
        notes=frozenset(notes),
        include_trace=_trace(entry["includes"]),
    )


def _trace_entry(trace: IncludeTrace | None) -> dict[str, Any] | None:
    if trace is None:
        return None
    home = trace.home
    return {
        "sought": trace.sought,
        "home": None if home is None else [home.path, home.how],
        "complete": trace.complete,
        "own": trace.own,
        "looks": [
            [
                look.href,
                list(look.chain),
                look.resolution.kind,
                look.resolution.path,
                look.resolution.problem,
                look.digest.hex(),
            ]
            for look in trace.looks
        ],
    }


def _trace(entry: Any) -> IncludeTrace | None:
    """The include trace an entry holds; ValueError unless every field has its type."""
    if entry is None:
        return None
    _expect(
        isinstance(entry, dict) and set(entry) == {"sought", "home", "complete", "own", "looks"}
    )
    home, own, looks = entry["home"], entry["own"], entry["looks"]
    _expect(isinstance(entry["sought"], bool) and isinstance(entry["complete"], bool))
    _expect(
        home is None
        or (
            isinstance(home, list)
            and len(home) == 2
            and all(isinstance(part, str) for part in home)
        )
    )
    _expect((own is None or isinstance(own, str)) and isinstance(looks, list))
    parsed = []
    for look in looks:
        _expect(isinstance(look, list) and len(look) == 6)
        href, chain, kind, target, problem, digest = look
        _expect(all(isinstance(text, str) for text in (href, kind, problem, digest)))
        _expect(isinstance(chain, list) and all(isinstance(hop, str) for hop in chain))
        _expect(target is None or isinstance(target, str))
        resolution = Resolution(kind, target, problem)
        parsed.append(Look(href, tuple(chain), resolution, bytes.fromhex(digest)))
    return IncludeTrace(
        entry["sought"],
        None if home is None else Home(home[0], home[1]),
        entry["complete"],
        own,
        parsed,
    )


def _expect(condition: bool) -> None:
    if not condition:
        raise ValueError("a damaged cache entry")


def _integer(value: Any, low: int, high: int) -> int:
    _expect(type(value) is int and low <= value <= high)
    return int(value)


def _finding(entry: Any, path: str, size: int) -> Finding:
    _expect(isinstance(entry, dict) and set(entry) == {*_FINDING_FIELDS, "severity", "fix"})
    for name in ("path", "code", "name", "message", "severity"):
        _expect(isinstance(entry[name], str))
    _expect(entry["path"] == path and entry["code"] in rule_codes())
    start = _integer(entry["start"], 0, size)
    _integer(entry["end"], start, size)
    for name in ("line", "column", "end_line", "end_column"):
        _integer(entry[name], 1, size + 1)
    _expect(isinstance(entry["in_broken_file"], bool))
    fix = entry["fix"]
    if fix is not None:
        _expect(isinstance(fix, dict) and set(fix) == {"applicability", "message", "edits"})
        _expect(fix["applicability"] in ("safe", "unsafe") and isinstance(fix["message"], str))
        _expect(isinstance(fix["edits"], list))
        edits = []
        for edit in fix["edits"]:
            _expect(isinstance(edit, list) and len(edit) == 3 and isinstance(edit[2], str))
            low = _integer(edit[0], 0, size)
            edits.append(Edit(low, _integer(edit[1], low, size), bytes.fromhex(edit[2])))
    return Finding(
        **{name: entry[name] for name in _FINDING_FIELDS},
        severity=Severity.parse(entry["severity"]),
        fix=None if fix is None else Fix(fix["applicability"], fix["message"], tuple(edits)),
    )


_FINDING_FIELDS = (
    "path", "code", "name", "message", "start", "end", "line", "column", "end_line", "end_column",
    "in_broken_file",
)  # fmt: skip
