"""``python -m pviaduct_lite``: see :mod:`pviaduct_lite.cli`."""

import sys

from .cli import main

sys.exit(main())
