"""``python -m airshipsim``: the command line (:mod:`airshipsim.cli`)."""

import sys

from airshipsim.cli import main

sys.exit(main())
