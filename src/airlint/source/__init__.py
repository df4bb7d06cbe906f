"""The bytes of a file: the lossless scanner, strict-XML check and byte-span edit helpers."""
