"""Fix builders: the edits that migrate legacy sections, expand presets and re-normalize tables."""
