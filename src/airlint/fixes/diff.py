"""Unified diffs of a fix's result, as ``git apply`` reads them."""

from __future__ import annotations

import difflib
import os
import re
from pathlib import Path

_LINE_RE = re.compile(rb"[^\n]*\n|[^\n]+")


def unified_diff(original: bytes, new: bytes, path: str) -> bytes:
    """A unified diff that ``git apply`` accepts: ``a/`` and ``b/`` prefixes, path relative to cwd."""
    name = _diff_path(path)
    lines = difflib.diff_bytes(
        difflib.unified_diff,
        _LINE_RE.findall(original),
        _LINE_RE.findall(new),
        quote_diff_name(b"a/" + name),
        quote_diff_name(b"b/" + name),
        lineterm=b"\n",
    )
    out = []
    for line in lines:
        out.append(line)
        if not line.endswith(b"\n"):
            out.append(b"\n\\ No newline at end of file\n")
    return b"".join(out)


_GIT_ESCAPES = {7: b"\\a", 8: b"\\b", 9: b"\\t", 10: b"\\n", 11: b"\\v", 12: b"\\f", 13: b"\\r"}
_GIT_ESCAPES.update({ord('"'): b'\\"', ord("\\"): b"\\\\"})


def quote_diff_name(name: bytes) -> bytes:
    """A diff header's name as git writes it: as is when it is printable ASCII without ``"``
    or ``\\``, else in double quotes with C escapes and every other byte (controls, DEL,
    and each byte of a non-ASCII name: bidi controls too) as ``\\ooo``; ``git apply`` reads
    both. A newline in a name then cannot start a forged line, nor ESC drive a terminal."""
    if all(32 <= byte < 127 and byte not in (34, 92) for byte in name):
        return name
    out = bytearray(b'"')
    for byte in name:
        if byte in _GIT_ESCAPES:
            out += _GIT_ESCAPES[byte]
        elif 32 <= byte < 127:
            out.append(byte)
        else:
            out += b"\\%03o" % byte
    return bytes(out + b'"')


def _diff_path(path: str) -> bytes:
    return os.fsencode(Path(os.path.relpath(path)).as_posix() if path != "-" else path)
