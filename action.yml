# A composite GitHub action: `uses: <this repository>@v<version>` installs airlint from the
# repository at that release tag (the runner checks it out into the action's folder) and runs
# `airlint check`: findings become annotations, or a SARIF file for code scanning when `sarif`
# names one. Linux and macOS runners. Documented in docs/ecosystem.md.
name: airlint
description: Lint Paparazzi UAV airframe files (mixing tables, command laws, servos, INDI, NPS).
author: airlint
branding:
  icon: check-circle
  color: blue

inputs:
  paths:
    description: Files or folders to check, separated by spaces (folders are searched for *.xml).
    default: "."
  args:
    description: More arguments for `airlint check`, separated by spaces (e.g. --strict).
    default: ""
  sarif:
    description: >-
      Write SARIF to this file instead of annotations, for github/codeql-action/upload-sarif
      (give that step `if: always()`, as this one fails when a finding fails the run).
    default: ""
  python:
    description: The Python interpreter (3.9 or newer) to install airlint with.
    default: python3

outputs:
  sarif:
    description: The SARIF file written, when `sarif` was given.
    value: ${{ steps.check.outputs.sarif }}

runs:
  using: composite
  steps:
    - name: Install airlint
      shell: bash
      env:
        AIRLINT_PYTHON: ${{ inputs.python }}
        AIRLINT_SOURCE: ${{ github.action_path }}
      run: |
        set -euo pipefail
        venv="$RUNNER_TEMP/airlint-venv"
        "$AIRLINT_PYTHON" -m venv "$venv"
        "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$AIRLINT_SOURCE"
        echo "$venv/bin" >> "$GITHUB_PATH"
    - name: airlint check
      id: check
      shell: bash
      env:
        AIRLINT_PATHS: ${{ inputs.paths }}
        AIRLINT_ARGS: ${{ inputs.args }}
        AIRLINT_SARIF: ${{ inputs.sarif }}
      run: |
        set -uo pipefail
        read -r -a paths <<< "$AIRLINT_PATHS"
        read -r -a args <<< "$AIRLINT_ARGS"
        airlint="$RUNNER_TEMP/airlint-venv/bin/airlint"
        status=0  # the runner's bash has -e: keep the status, write the output, then fail
        if [ -n "$AIRLINT_SARIF" ]; then
          "$airlint" check --format sarif ${args[@]+"${args[@]}"} -- ${paths[@]+"${paths[@]}"} > "$AIRLINT_SARIF" || status=$?
          echo "sarif=$AIRLINT_SARIF" >> "$GITHUB_OUTPUT"
        else
          "$airlint" check --format github ${args[@]+"${args[@]}"} -- ${paths[@]+"${paths[@]}"} || status=$?
        fi
        exit "$status"
