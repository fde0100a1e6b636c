"""``python -m airshipsim``: the command line (``airshipsim.cli``)."""

import sys

from airshipsim.cli import main

sys.exit(main())
