"""Judgements about a table that rules and show share: read-back fit, repairs, explanation."""
