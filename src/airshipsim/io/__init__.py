"""Reading and validating user files (airship parameters, scenarios) with clear errors."""
