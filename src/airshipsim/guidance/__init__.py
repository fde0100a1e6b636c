"""References: positioning on a virtual circle, sampled paths (3-D mission, straight lines)."""
