"""``python -m robpath`` runs the command line."""

from robpath.cli import main

raise SystemExit(main())
