# pre-commit hooks for Paparazzi airframe files (https://pre-commit.com/#new-hooks).
- id: airlint
  name: airlint
  description: Lint Paparazzi airframe files (motor mixing, wiring, INDI, simulator).
  entry: airlint check
  language: python
  types: [xml]
  files: airframes/
  require_serial: true  # one run over all the files: airlint spreads them over its own workers, and says its summary and notes once
  verbose: true  # warnings do not fail the commit: show them all the same
  minimum_pre_commit_version: "2.9.2"
- id: airlint-fix
  name: airlint (fix)
  description: Apply airlint's safe fixes to Paparazzi airframe files; fails when it changed one.
  entry: airlint fix --exit-non-zero-on-fix
  language: python
  types: [xml]
  files: airframes/
  require_serial: true  # one run over all the files: airlint spreads them over its own workers, and says its summary and notes once
  minimum_pre_commit_version: "2.9.2"
