"""``python -m opspace.apps`` runs the ``opspace`` command."""

import sys

from opspace.apps.cli import main

sys.exit(main())
