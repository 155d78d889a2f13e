"""``python -m pochhammer`` is the ``pochhammer`` command."""

import sys

from .cli import main

sys.exit(main())
