"""`python -m cjoint ...` is the `cjoint` command (for environments where the script is not on PATH)."""

import sys

from runner.cli import main

sys.exit(main())
