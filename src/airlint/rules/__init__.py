"""The rules: one package per family, one module per rule, and the engine that runs them.

See :mod:`airlint.rules.base` for what a rule is and :mod:`airlint.rules.linting` for how one file
is linted.
"""
