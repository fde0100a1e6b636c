"""Reproduce section IV of the paper: cases, metrics, claims, figures and the report."""
