"""``python -m pviaduct_lite``: see :mod:`pviaduct_lite.interfaces.cli`."""

import sys

from .interfaces.cli import main

sys.exit(main())
