"""Applying fixes: the fix loop and its checks, the byte-span edits, diffs, and the one writer.

:mod:`~airlint.fixes.loop` runs the rounds, :mod:`~airlint.fixes.verification` checks each,
:mod:`~airlint.fixes.pieces` splices edits and maps offsets, :mod:`~airlint.fixes.diff` prints
the result as a diff and :mod:`~airlint.fixes.writer` locks a file and replaces it atomically.
"""
