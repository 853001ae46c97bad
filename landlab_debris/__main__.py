"""``python -m landlab_debris``: the ``landlab-debris`` command."""

import sys

from .cli import main

sys.exit(main())
