"""Pure mixing math: effectiveness, pseudo-inverse, normalizations, read-back; geometry files and presets."""
