#!/usr/bin/env python3
"""Run `identify` from a checkout: `python cli.py analyze puma560 --method fixed-point`.

The installed console script is `identify` (kinident.cli:main); this file only forwards. From a
checkout whose dependencies are not installed it says so in one line instead of a traceback.
"""
import sys

if __name__ == "__main__":
    try:
        from kinident.cli import main
    except ModuleNotFoundError as exc:
        if exc.name and exc.name.split(".")[0] != "identify":
            sys.exit(f"identify: the dependency {exc.name!r} is missing; install the tool first: "
                     "python3 -m pip install .  (see README.md)")
        raise
    except KeyboardInterrupt:  # Ctrl-C while the modules load: one line, as later
        print("identify: interrupted; nothing written", file=sys.stderr)
        sys.exit(130)
    sys.exit(main())
