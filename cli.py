#!/usr/bin/env python3
"""Run `identify` from a checkout: `python cli.py analyze puma560 --method fixed-point`.
The installed console script is `identify` (identify.cli:main); this file only forwards."""
import sys

from identify.cli import main

if __name__ == "__main__":
    sys.exit(main())
