"""airlint: lint and fix the motor-mixing tables of Paparazzi airframe files."""

__version__ = "0.3.4"
"""The release, following semver: CHANGELOG.md has its section, and the docs pin its tag."""
