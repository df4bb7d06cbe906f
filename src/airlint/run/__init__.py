"""A run over many files: discovery, configuration, the result cache and worker processes."""
