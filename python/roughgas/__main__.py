"""python3 -m roughgas ARGS: the roughgas program (the one roughgas.run
starts: $ROUGHGAS_BIN, the installed one, the package's bundled one, the
source tree's) with ARGS, its exit status returned."""
import os
import sys

from .cli import program_path
from .errors import CommandError


def main(argv=None):
    args = sys.argv[1:] if argv is None else list(argv)
    try:
        prog = program_path()
    except CommandError as exc:
        sys.stderr.write(str(exc) + "\n")
        return 127
    os.execv(prog, ["roughgas"] + args)
    return 127  # not reached: execv replaces this process


if __name__ == "__main__":
    sys.exit(main())
