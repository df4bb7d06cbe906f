"""What one ``check`` or ``fix`` invocation was asked, and what follows from it per file.

The command layer builds one :class:`Settings` from its arguments; the run layer reads only it.
The configuration files, the ``--select``/``--ignore`` lists and the configured geometries are
resolved on first use, once per invocation, so a bad one is reported when it is first needed.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.fixers.request import FixRequest
from airlint.math.layout import Geometry
from airlint.reporters import FORMATS
from airlint.rules.base import LintOptions, rule_codes
from airlint.run.config import (
    Config,
    Resolver,
    Selection,
    expand_severities,
    parse_codes,
)
from airlint.run.runner import load_geometry_spec
from airlint.source.regular_files import DEFAULT_MAX_BYTES


@dataclass
class _Resolved:
    """What the settings resolve once per run: the configuration, the codes selected and ignored."""

    resolver: Resolver
    select: tuple[str, ...] | None
    ignore: tuple[str, ...]
    geometries: dict[str, Geometry] = field(default_factory=dict)
    selections: dict[tuple[object, ...], Callable[[str], bool]] = field(default_factory=dict)
    """One ``enabled`` per distinct selection: the engine plans a run once per selection."""


@dataclass
class Settings:
    """The command line of one invocation (``check`` and ``fix`` share the lint part)."""

    paths: list[str] = field(default_factory=lambda: ["."])
    geometry: str | None = None  # --geometry FILE|PRESET
    stdin_filename: str | None = None
    select: str | None = None
    ignore: str | None = None
    config: list[str] = field(default_factory=list)  # --config KEY=VALUE|FILE, in order
    isolated: bool = False
    paparazzi_home: str | None = None
    fail_on: str | None = None
    strict: bool = False
    format: str | None = None
    max_file_size: int = DEFAULT_MAX_BYTES  # --max-file-size: the most bytes read of a file
    no_ignore: bool = False  # also search hidden folders, node_modules and git-ignored files
    # check
    jobs: int | None = None
    no_cache: bool = False
    add_suppressions: bool = False
    # fix
    unsafe_fixes: bool = False
    diff: bool = False
    show_fixes: bool = False
    exit_non_zero_on_fix: bool = False
    fix_request: FixRequest = field(default_factory=FixRequest)

    @cached_property
    def _resolved(self) -> _Resolved:
        return _Resolved(
            Resolver.from_arguments(self.config, self.isolated, bool(self.paparazzi_home)),
            parse_codes(self.select, "--select") if self.select is not None else None,
            parse_codes(self.ignore, "--ignore") if self.ignore else (),
        )

    def config_for(self, path: str) -> tuple[Config, str]:
        """The configuration governing ``path`` and the path it is judged by (``-`` → stdin)."""
        where = (self.stdin_filename or ".") if path == "-" else path
        return self._resolved.resolver.for_path(where), where

    def lint_options(self, path: str) -> LintOptions:
        """The lint options for one file: configuration and command line merged."""
        state = self._resolved
        config, where = self.config_for(path)
        ignored, spec = _by_glob(config, where)
        key = (config.select, config.ignore, state.select, state.ignore, ignored)
        enabled = state.selections.get(key)
        if enabled is None:
            selection = Selection(
                [(config.select, config.ignore or ()), (state.select, state.ignore)]
            )
            codes = frozenset(code for code in rule_codes() if selection.enabled(code, ignored))
            enabled = state.selections[key] = codes.__contains__
        options = LintOptions(
            severities=expand_severities(config.severity, rule_codes()) if config.severity else {},
            enabled=enabled,
            normalization=config.normalization,
            paparazzi_home=os.path.abspath(self.paparazzi_home)
            if self.paparazzi_home
            else config.paparazzi_home,
        )
        if spec is not None:
            if spec not in state.geometries:
                state.geometries[spec] = load_geometry_spec(spec)
            options.geometry = state.geometries[spec]
        return options

    def fail_level(self, path: str) -> Severity:
        """``--fail-on``, else ``--strict``, else the file's ``fail-on``, else error."""
        if self.fail_on:
            return Severity.parse(self.fail_on)
        if self.strict:
            return Severity.WARNING
        level = self.config_for(path)[0].fail_on
        return Severity.ERROR if level is None else level

    def output_format(self) -> str:
        """``--format``, else the current folder's configuration, else github in GitHub
        Actions, else text."""
        chosen = self.format or self.config_for(".")[0].format
        if chosen is None:
            chosen = "github" if os.environ.get("GITHUB_ACTIONS") == "true" else "text"
        if chosen not in FORMATS:
            raise UsageError(f"unknown format {chosen!r} (choose from {', '.join(FORMATS)})")
        return chosen


def _by_glob(config: Config, where: str) -> tuple[tuple[str, ...], str | None]:
    """The codes ``config``'s per-file-ignores turn off for the file at ``where``, and the
    layout its geometry globs declare for it (the file's real path is found only for them)."""
    if not (config.per_file_ignores or config.geometry):
        return (), None
    file = os.path.realpath(where)
    ignored = tuple(
        code
        for glob, codes in config.per_file_ignores or ()
        if glob.matches(file)
        for code in codes
    )
    spec = next((spec for glob, spec in config.geometry or () if glob.matches(file)), None)
    return ignored, spec
