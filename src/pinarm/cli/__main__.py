"""``python -m pinarm.cli``: the same as the ``pinarm`` command."""

import sys

from pinarm.cli import main

if __name__ == "__main__":
    sys.exit(main())
