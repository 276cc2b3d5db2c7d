"""Developer tools: the calibration of the cost constants (fit_resources)."""
