"""Analysis: trim, linearisation and modes (and, with the control issue, metrics and claims)."""
