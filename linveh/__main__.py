"""``python -m linveh`` = the ``linveh`` command."""
import sys

from linveh.cli import main

sys.exit(main())
