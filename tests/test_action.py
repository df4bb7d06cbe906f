"""The composite GitHub action (action.yml), its steps run in bash as a runner runs them.

The runner would check the action out at the pinned release tag into ``github.action_path``; here a
copy of the project's package files stands for it. Expressions (``${{ inputs.X }}``,
``${{ github.action_path }}``) are replaced as the runner replaces them, and the runner's files
(``GITHUB_PATH``, ``GITHUB_OUTPUT``, ``GITHUB_STEP_SUMMARY``) are temporary files. Installing
airlint into a fresh virtual environment takes a few seconds with pip's cache, so the test is
marked slow.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from airlint import __version__
from tests.conftest import FIXTURES, ROOT

yaml = pytest.importorskip("yaml")  # PyYAML comes with pre-commit, a test extra

ACTION = ROOT / "action.yml"
EXPRESSION = re.compile(r"\$\{\{\s*([\w.-]+)\s*\}\}")


def action() -> dict[str, Any]:
    loaded: dict[str, Any] = yaml.safe_load(ACTION.read_text(encoding="utf-8"))
    return loaded


def test_the_action_is_composite_and_quotes_its_inputs() -> None:
    spec = action()
    assert spec["runs"]["using"] == "composite"
    for step in spec["runs"]["steps"]:
        assert step["shell"] == "bash"
        # inputs reach the scripts through env only, never pasted into the code (injection)
        assert "${{" not in step["run"], step["name"]


def _run_steps(
    tmp_path: Path, inputs: dict[str, str], workspace: Path
) -> tuple[int, str, dict[str, str]]:
    spec = action()
    values = {name: str(item.get("default", "")) for name, item in spec["inputs"].items()}
    values.update(inputs)
    source = tmp_path / "action"
    source.mkdir(parents=True)
    for name in ("pyproject.toml", "README.md", "src"):
        if (ROOT / name).is_dir():
            shutil.copytree(
                ROOT / name,
                source / name,
                ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"),
            )
        else:
            shutil.copy(ROOT / name, source / name)
    runner_files = {name: tmp_path / name for name in ("path", "output", "summary")}
    for file in runner_files.values():
        file.write_text("")
    context = {f"inputs.{name}": value for name, value in values.items()}
    context["github.action_path"] = str(source)
    base = {
        key: value
        for key, value in os.environ.items()
        if key in ("PATH", "HOME", "LANG", "TMPDIR", "PIP_INDEX_URL", "PIP_FIND_LINKS")
        or key.startswith("PIP_")
    }
    base.update(
        GITHUB_ACTIONS="true",
        CI="true",
        RUNNER_TEMP=str(tmp_path / "runner_temp"),
        GITHUB_PATH=str(runner_files["path"]),
        GITHUB_OUTPUT=str(runner_files["output"]),
        GITHUB_STEP_SUMMARY=str(runner_files["summary"]),
        AIRLINT_CACHE_DIR=str(tmp_path / "cache"),
    )
    (tmp_path / "runner_temp").mkdir()
    output = ""
    status = 0
    for step in spec["runs"]["steps"]:
        env = dict(base)
        for key, value in step.get("env", {}).items():
            env[key] = EXPRESSION.sub(lambda match: context[match.group(1)], str(value))
        done = subprocess.run(
            ["bash", "--noprofile", "--norc", "-e", "-o", "pipefail", "-c", step["run"]],
            cwd=workspace,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        output += done.stdout
        status = done.returncode
        if status != 0 and step.get("id") != "check":
            raise AssertionError(f"step {step['name']!r} failed:\n{done.stdout}\n{done.stderr}")
    outputs = dict(
        line.split("=", 1) for line in runner_files["output"].read_text().splitlines() if line
    )
    return status, output, outputs


@pytest.fixture
def workspace(tmp_path: Path) -> Path:
    folder = tmp_path / "workspace" / "conf" / "airframes"
    folder.mkdir(parents=True)
    shutil.copy(FIXTURES / "seed_supervision_typo.xml", folder / "hexa.xml")
    shutil.copy(FIXTURES / "AL201_uncontrollable_pass.xml", folder / "tricopter.xml")
    return tmp_path / "workspace"


@pytest.mark.slow
def test_the_action_annotates_and_writes_sarif(tmp_path: Path, workspace: Path) -> None:
    status, output, _ = _run_steps(tmp_path / "one", {"paths": "conf/airframes"}, workspace)
    assert status == 1  # the typo's AL202 is an error
    assert "::error file=conf/airframes/hexa.xml,line=13" in output
    assert "::warning file=conf/airframes/hexa.xml,line=5" in output  # AL109

    arguments = {"paths": "conf/airframes", "args": "--ignore AL202"}
    status, output, _ = _run_steps(tmp_path / "two", arguments, workspace)
    assert status == 0 and "::warning file=conf/airframes/hexa.xml,line=5" in output
    arguments["args"] += " --strict"
    status, output, _ = _run_steps(tmp_path / "two-strict", arguments, workspace)
    assert status == 1

    status, _, outputs = _run_steps(
        tmp_path / "three",
        {"paths": "conf/airframes", "sarif": "airlint.sarif", "args": "--strict"},
        workspace,
    )
    assert status == 1 and outputs["sarif"] == "airlint.sarif"
    sarif = json.loads((workspace / "airlint.sarif").read_text())
    results = sarif["runs"][0]["results"]
    assert {result["ruleId"] for result in results} >= {"AL202", "AL109"}


def test_the_documented_workflow_uses_the_action() -> None:
    text = (ROOT / "docs" / "ecosystem.md").read_text(encoding="utf-8")
    workflows = [
        yaml.safe_load(block)
        for block in re.findall(r"```yaml\n(.*?)```", text, flags=re.DOTALL)
        if "runs-on" in block
    ]
    steps = [
        step for workflow in workflows for job in workflow["jobs"].values() for step in job["steps"]
    ]
    uses = [step["uses"] for step in steps if "uses" in step]
    assert f"OWNER/airlint@v{__version__}" in uses, uses
