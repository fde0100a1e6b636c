"""Figures of the paper's section IV and the HTML report (matplotlib, headless Agg)."""
