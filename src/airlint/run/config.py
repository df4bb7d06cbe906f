"""Configuration: ``[tool.airlint]`` in ``pyproject.toml`` or the top level of ``airlint.toml``.

The configuration of a file is the closest one found walking up from its folder, never above its
repository (:func:`airlint.paths.repository`; ``airlint.toml`` before ``pyproject.toml`` in one
folder; a ``pyproject.toml`` counts only with a ``[tool.airlint]`` table). ``--config KEY=VALUE`` overrides single keys; ``--config FILE`` uses one
file for every path; ``--isolated`` ignores configuration files. Globs and paths in a file are
relative to its folder; in an override, to the current folder.

A configuration file cannot send includes out of its repository: its ``paparazzi-home`` must
lie inside the file's folder or the git work tree that holds it, unless the invocation names
that same tree (``PAPARAZZI_HOME``); ``--paparazzi-home`` and ``--config paparazzi-home=...``
are the invocation's own and may name any folder. Its geometry files, too, must lie in its
folder or the git work tree holding it.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field, fields, replace
from functools import cache
from typing import Any, Callable

from airlint import toml
from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.math.conventions import NORMALIZATIONS
from airlint.paths import ancestors, relative, repository, within, work_tree
from airlint.reporters import FORMATS
from airlint.rules.base import rule_codes, rule_names
from airlint.source.regular_files import read_regular

CONFIG_NAMES = ("airlint.toml", "pyproject.toml")
KEYS = (
    "select",
    "ignore",
    "per-file-ignores",
    "severity",
    "fail-on",
    "paparazzi-home",
    "normalization",
    "geometry",
    "format",
    "dtd-note",
)


@dataclass(frozen=True)
class Glob:
    """A glob relative to ``root``; without a ``/`` it also matches a file's name anywhere."""

    root: str
    pattern: str

    def matches(self, path: str) -> bool:
        """Whether the absolute, normalized ``path`` matches."""
        inside = relative(path, self.root)
        if inside is None:
            return False
        regex = _glob_regex(self.pattern)
        return bool(regex.fullmatch(inside)) or (
            "/" not in self.pattern and bool(regex.fullmatch(os.path.basename(path)))
        )


@dataclass(frozen=True)
class Config:
    """One configuration file (or the overrides); ``None`` and empty fields are unset."""

    source: str = "defaults"
    select: tuple[str, ...] | None = None
    ignore: tuple[str, ...] | None = None
    per_file_ignores: tuple[tuple[Glob, tuple[str, ...]], ...] | None = None
    severity: dict[str, Severity] | None = None
    fail_on: Severity | None = None
    paparazzi_home: str | None = None
    normalization: str | None = None
    geometry: tuple[tuple[Glob, str], ...] | None = None  # glob -> preset name or file path
    format: str | None = None
    dtd_note: bool | None = None  # false: no note about DTDs that could not be checked

    def merged(self, overrides: Config) -> Config:
        """This configuration with every key that ``overrides`` sets replaced."""
        changes = {
            name: getattr(overrides, name)
            for name in (spec.name for spec in fields(self))
            if name != "source" and getattr(overrides, name) is not None
        }
        return replace(self, **changes)


@dataclass
class Selection:
    """Which rules run: each layer's ``select`` (if set) restarts the set, its ``ignore`` removes."""

    layers: list[tuple[tuple[str, ...] | None, tuple[str, ...]]] = field(default_factory=list)

    def enabled(self, code: str, ignored: tuple[str, ...] = ()) -> bool:
        on = True
        for select, ignore in self.layers:
            if select is not None:
                on = _matches(code, select)
            if _matches(code, ignore):
                on = False
        return on and not _matches(code, ignored)


def _matches(code: str, selectors: tuple[str, ...]) -> bool:
    return any(selector == "ALL" or code.startswith(selector) for selector in selectors)


@cache
def _glob_regex(pattern: str) -> re.Pattern[str]:
    """``**/`` is any folders, ``*`` and ``?`` stay within one path component, ``[..]`` a set."""
    parts, index = [], 0
    while index < len(pattern):
        if pattern.startswith("**/", index):
            parts.append("(?:.*/)?")
            index += 3
        elif pattern.startswith("**", index):
            parts.append(".*")
            index += 2
        elif pattern[index] == "*":
            parts.append("[^/]*")
            index += 1
        elif pattern[index] == "?":
            parts.append("[^/]")
            index += 1
        elif pattern[index] == "[" and "]" in pattern[index + 2 :]:
            end = pattern.index("]", index + 2)
            body = pattern[index + 1 : end]
            parts.append(
                "[" + ("^" + body[1:] if body.startswith("!") else body).replace("\\", "\\\\") + "]"
            )
            index = end + 1
        else:
            parts.append(re.escape(pattern[index]))
            index += 1
    return re.compile("".join(parts))


def expand_severities(table: dict[str, Severity], codes: Iterable[str]) -> dict[str, Severity]:
    """Per-code severities from codes or prefixes; the longest matching prefix wins."""
    expanded = {}
    for code in codes:
        matching = [
            selector for selector in table if selector == "ALL" or code.startswith(selector)
        ]
        if matching:
            best = max(matching, key=lambda selector: 0 if selector == "ALL" else len(selector))
            expanded[code] = table[best]
    return expanded


def check_codes(codes: tuple[str, ...], where: str) -> None:
    """Raise a one-line UsageError naming every selector that matches no rule."""
    known = rule_codes()
    unknown = [c for c in codes if c != "ALL" and not any(k.startswith(c) for k in known)]
    if unknown:
        plural = "s" if len(unknown) > 1 else ""
        raise UsageError(f"{where}: unknown rule code{plural} {', '.join(unknown)}")


def selectors(words: Iterable[str], where: str) -> tuple[str, ...]:
    """Rule selectors as codes: a code or prefix in any case (``al2``), ``ALL``, or a rule's
    name (``inconsistent-yaw``), as ``airlint rule`` takes them. A word that selects no rule is
    a one-line UsageError that quotes it as written."""
    names = rule_names()
    known = rule_codes()
    codes, unknown = [], []
    for word in words:
        code = names.get(word.strip().lower()) or word.strip().upper()
        if code != "ALL" and not any(k.startswith(code) for k in known):
            unknown.append(word.strip())
        codes.append(code)
    if unknown:
        plural = "s" if len(unknown) > 1 else ""
        raise UsageError(
            f"{where}: unknown rule code{plural} or name{plural} {', '.join(unknown)} "
            "(airlint rule --all lists them)"
        )
    return tuple(codes)


def parse_codes(text: str, where: str) -> tuple[str, ...]:
    """A comma list from the command line, e.g. ``AL2,AL101,inconsistent-yaw``."""
    return selectors((word for word in text.split(",") if word.strip()), where)


def find_config(folder: str, bound: str) -> str | None:
    """The closest configuration file at or above ``folder`` and inside the real folder
    ``bound`` (the repository): discovery never climbs above it, and never reads a file that
    a symlink takes out of it."""
    for candidate in ancestors(folder):
        real = os.path.realpath(candidate)
        if not within(real, bound):
            break
        for name in CONFIG_NAMES:
            path = os.path.join(candidate, name)
            if (
                os.path.lexists(path)
                and not os.path.isdir(path)
                and within(os.path.realpath(path), bound)
                and (name != "pyproject.toml" or _has_airlint_table(path))
            ):
                return path
        if real == bound:
            break
    return None


MAX_CONFIG_BYTES = 1 << 20
"""The most a configuration file may hold."""


def _read_bytes(path: str) -> bytes:
    return read_regular(path, MAX_CONFIG_BYTES)


def _has_airlint_table(path: str) -> bool:
    try:
        data = _read_bytes(path)
    except OSError:
        return True  # let load_config say why it cannot be read
    if b"airlint" not in data and b"\\u" not in data and b"\\U" not in data:
        return False  # the table's name is neither written nor escaped: no TOML to parse
    try:
        return "airlint" in _parse_toml(path, data).get("tool", {})
    except UsageError:
        return b"[tool.airlint" in data  # a broken file: let load_config report it


def _read_toml(path: str) -> dict[str, Any]:
    try:
        data = _read_bytes(path)
    except OSError as error:
        raise UsageError(f"{shown_path(path)}: cannot read: {error.strerror or error}") from None
    return _parse_toml(path, data)


def _parse_toml(path: str, data: bytes) -> dict[str, Any]:
    tomllib = toml.tomllib()
    try:
        table: dict[str, Any] = tomllib.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        hint = ""
        if str(error).startswith("Invalid value"):  # most often a bare word: format = json
            hint = '; a string needs quotes in TOML, e.g. format = "json"'
        raise UsageError(f"{shown_path(path)}: invalid TOML: {error}{hint}") from None
    except ValueError as error:  # tomllib's int() and datetime() raise their own
        raise UsageError(f"{shown_path(path)}: invalid TOML: {error}") from None
    except RecursionError:
        raise UsageError(f"{shown_path(path)}: invalid TOML: nested too deeply") from None
    return table


def shown_path(path: str) -> str:
    """``path`` as messages show it: relative to the current folder when it is inside it."""
    path = os.path.normpath(path)
    try:
        inside = os.path.relpath(path)
    except ValueError:  # another drive
        return path
    return path if inside.startswith("..") else inside


def load_config(path: str) -> Config:
    """Read and validate one configuration file."""
    table: Any = _read_toml(path)
    if os.path.basename(path) == "pyproject.toml":
        table = table.get("tool", {}).get("airlint", {})
        where = f"{shown_path(path)} [tool.airlint]"
    else:
        where = shown_path(path)
    if not isinstance(table, dict):
        raise UsageError(f"{where}: must be a table")
    folder = os.path.realpath(os.path.dirname(path))
    return parse_table(table, folder, where, reach(folder))


def reach(folder: str) -> str:
    """Where the files a configuration file in the real ``folder`` names may lie: the git
    work tree holding it, else that folder."""
    return work_tree(folder) or folder


def parse_override(text: str) -> Config:
    """``--config KEY=VALUE`` with a TOML value, relative to the current folder."""
    tomllib = toml.tomllib()
    try:
        table = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, ValueError, RecursionError) as error:
        raise UsageError(
            f"--config {text!r}: not a config file nor KEY=VALUE in TOML ({error}){_quoting(text)}"
        ) from None
    return parse_table(table, os.getcwd(), f"--config {text!r}")


def _quoting(text: str) -> str:
    """A hint for ``KEY=VALUE`` whose value is a bare word: TOML strings need quotes."""
    key, equals, value = (part.strip() for part in text.partition("="))
    if not equals or not key or not value or value[0] in "\"'[{" or value in ("true", "false"):
        return ""
    if value.replace(".", "", 1).lstrip("+-").isdigit():
        return ""
    words = [word.strip() for word in value.split(",")] if key in ("select", "ignore") else []
    strings = [_toml_string(word) for word in words if word]
    example = f"{key}=[{', '.join(strings)}]" if strings else f"{key}={_toml_string(value)}"
    return f"; a string needs quotes in TOML, e.g. --config '{example}'"


def _toml_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def parse_table(table: dict[str, Any], root: str, where: str, bound: str | None = None) -> Config:
    """Validate one table; paths in it are relative to ``root``, and the files it names must
    lie in the real folder ``bound`` (a configuration file's repository; None: anywhere)."""
    unknown = [key for key in table if key not in KEYS]
    if unknown:
        plural = "s" if len(unknown) > 1 else ""
        raise UsageError(
            f"{where}: unknown key{plural} {', '.join(unknown)} (known: {', '.join(KEYS)})"
        )
    parsed: dict[str, Any] = {}
    for key, value in table.items():
        if key == "geometry":
            parsed[key] = _geometry(value, root, f"{where}: {key}", bound)
        else:
            parsed[key.replace("-", "_")] = _PARSERS[key](value, root, f"{where}: {key}")
    return Config(source=where, **parsed)


def _fail(where: str, expected: str) -> UsageError:
    return UsageError(f"{where} must be {expected}")


def _code_list(value: Any, root: str, where: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(code, str) for code in value):
        raise _fail(where, "a list of rule codes")
    return selectors(value, where)


def _severity(value: Any, root: str, where: str) -> Severity:
    if not isinstance(value, str):
        raise _fail(where, "error, warning or info")
    try:
        return Severity.parse(value)
    except ValueError:
        raise _fail(where, "error, warning or info") from None


def _choice(choices: tuple[str, ...]) -> Callable[[Any, str, str], str]:
    def parse(value: Any, root: str, where: str) -> str:
        if value not in choices:
            raise _fail(where, " or ".join(choices))
        return str(value)

    return parse


def _formats() -> tuple[str, ...]:

    return FORMATS


def _format(value: Any, root: str, where: str) -> str:
    return _choice(_formats())(value, root, where)


def _boolean(value: Any, root: str, where: str) -> bool:
    if not isinstance(value, bool):
        raise _fail(where, "true or false")
    return value


def _table(value: Any, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise _fail(where, "a table")
    return value


def _per_file_ignores(
    value: Any, root: str, where: str
) -> tuple[tuple[Glob, tuple[str, ...]], ...]:
    return tuple(
        (Glob(root, glob), _code_list(codes, root, f"{where}: {glob!r}"))
        for glob, codes in _table(value, where).items()
    )


def _severities(value: Any, root: str, where: str) -> dict[str, Severity]:
    table = _table(value, where)
    check_codes(tuple(code.upper() for code in table), where)
    return {
        code.upper(): _severity(level, root, f"{where}: {code}") for code, level in table.items()
    }


def _path(value: Any, root: str, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise _fail(where, "a path")
    return os.path.normpath(os.path.join(root, os.path.expanduser(value)))


def _folder(value: Any, root: str, where: str) -> str:
    path = _path(value, root, where)
    if not os.path.isdir(path):
        raise UsageError(f"{where}: {value!r}: no such folder")
    return path


def _geometry(
    value: Any, root: str, where: str, bound: str | None = None
) -> tuple[tuple[Glob, str], ...]:
    """Globs to presets or geometry files; a file must lie in ``bound`` (when given), its
    symlinks resolved, and is named in no message when it does not (nor are its keys)."""
    entries = []
    for glob, spec in _table(value, where).items():
        if not isinstance(spec, str) or not spec:
            raise _fail(f"{where}: {glob!r}", "a preset name or a geometry file")
        is_file = spec.endswith(".toml") or "/" in spec or os.sep in spec
        if is_file:
            spec = _path(spec, root, where)
            if bound is not None and not within(os.path.realpath(spec), bound):
                raise UsageError(
                    f"{where}: {glob!r}: the geometry file lies outside the repository "
                    f"{shown_path(bound)}; a configuration file may name only files in it "
                    "(name that file with --geometry)"
                )
        entries.append((Glob(root, glob), spec))
    return tuple(entries)


_PARSERS: dict[str, Callable[[Any, str, str], Any]] = {
    "select": _code_list,
    "ignore": _code_list,
    "per-file-ignores": _per_file_ignores,
    "severity": _severities,
    "fail-on": _severity,
    "paparazzi-home": _folder,
    "normalization": _choice(NORMALIZATIONS),
    "geometry": _geometry,  # with the file's bound: see parse_table
    "format": _format,
    "dtd-note": _boolean,
}


@dataclass
class Resolver:
    """Finds and caches the configuration of each file of a run."""

    overrides: Config = field(default_factory=Config)
    config_file: str | None = None  # --config FILE: used for every path
    isolated: bool = False
    home_given: bool = False  # --paparazzi-home: a configured paparazzi-home is not used
    _by_folder: dict[str, Config] = field(default_factory=dict)
    _by_file: dict[str, Config] = field(default_factory=dict)

    @classmethod
    def from_arguments(
        cls, values: list[str], isolated: bool, home_given: bool = False
    ) -> Resolver:
        """From the ``--config`` values (files or KEY=VALUE overrides), ``--isolated`` and
        whether ``--paparazzi-home`` was given."""
        overrides, config_file = Config(source="--config"), None
        for value in values:
            if os.path.exists(value) and not os.path.isfile(value) and "=" not in value:
                raise UsageError(f"--config {value}: not a regular file")
            if os.path.isfile(value):
                if config_file is not None:
                    raise UsageError(f"--config {value}: only one configuration file can be given")
                if isolated:
                    raise UsageError("--config FILE and --isolated cannot be combined")
                config_file = os.path.normpath(value)
            elif "=" in value:
                overrides = overrides.merged(parse_override(value))
            else:
                raise UsageError(f"--config {value}: no such file, and not KEY=VALUE")
        return cls(overrides, config_file, isolated, home_given)

    def for_path(self, path: str) -> Config:
        """The configuration that governs ``path`` (a file or folder), overrides applied."""
        target = os.path.abspath(path)
        folder = target if os.path.isdir(target) else os.path.dirname(target)
        config = self._by_folder.get(folder)
        if config is None:
            base = self._base(folder, path)
            config = self._by_folder[folder] = base.merged(self.overrides)
        return config

    def _base(self, folder: str, path: str) -> Config:
        if self.isolated:
            return Config()
        found = self.config_file or find_config(folder, repository(path))
        if found is None:
            return Config()
        key = os.path.realpath(found)
        if key not in self._by_file:
            config = load_config(found)
            if not self.home_given:
                check_home(config, found)
            self._by_file[key] = config
        return self._by_file[key]


def check_home(config: Config, path: str) -> None:
    """Raise a UsageError when the ``paparazzi-home`` of the configuration file ``path`` lies
    outside the file's folder and the git work tree holding it, and ``PAPARAZZI_HOME`` does
    not name that same folder: a repository's configuration must not let its includes probe
    the rest of the machine."""
    if config.paparazzi_home is None:
        return
    home = os.path.realpath(config.paparazzi_home)
    environment = os.environ.get("PAPARAZZI_HOME")
    if environment and os.path.realpath(environment) == home:
        return
    folder = os.path.realpath(os.path.dirname(path))
    tree = work_tree(folder)
    bounds = [folder] if tree is None else [folder, tree]
    if any(within(home, bound) for bound in bounds):
        return
    where = "repository" if len(bounds) > 1 else "folder"
    raise UsageError(
        f"{config.source}: paparazzi-home {shown_path(config.paparazzi_home)} lies "
        f"outside its {where} {shown_path(bounds[-1])}, and a configuration file may "
        "send includes only into its own folder or repository; name that tree with "
        "--paparazzi-home or PAPARAZZI_HOME"
    )
