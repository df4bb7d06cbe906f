"""Errors that end a command with a one-line message and exit status 2."""

from __future__ import annotations


class UsageError(Exception):
    """A bad argument, an unreadable input or a bad geometry: reported in one line, exit 2."""
