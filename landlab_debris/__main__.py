"""``python -m landlab_debris``: the ``landlab-debris`` command."""

import sys

from .workflows.cli import main

sys.exit(main())
