"""The version, kept apart so that `identify --version` needs no third-party package."""
__version__ = "0.2.0"
