"""``python -m impedance_lab.studies.reconstruction``: see :mod:`.cli`."""

import sys

from .cli import main

sys.exit(main())
