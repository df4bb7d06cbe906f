# pre-commit hooks for working on airlint itself: `pip install -e '.[dev]' && pre-commit install`.
# Every hook runs the tool installed in the current environment (`language: system`), so a
# commit needs no network and uses the versions the `dev` extra pins.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude
        language: system
        types: [python]
      - id: mypy
        name: mypy (strict, src and tests)
        entry: mypy
        language: system
        types: [python]
        pass_filenames: false
