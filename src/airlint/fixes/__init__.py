"""The fix engine: apply findings' edits, verify, and write files atomically."""
