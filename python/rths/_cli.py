"""The `rths` command of a pip-installed package: runs the executable the package carries."""

import os
import sys


def main():
    exe = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bin", "rths")
    if not os.access(exe, os.X_OK):
        sys.stderr.write("rths: the package has no executable at %s; reinstall it (pip install .)\n" % exe)
        return 2
    os.execv(exe, [exe] + sys.argv[1:])
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main())
