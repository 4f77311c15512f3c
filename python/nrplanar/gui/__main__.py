"""``python -m nrplanar.gui [FILE]``: the simulation window."""

import sys

from . import main

sys.exit(main())
