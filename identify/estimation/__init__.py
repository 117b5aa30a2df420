"""Layer 6, estimation: calibration from measured data (filled by the calibration work)."""
