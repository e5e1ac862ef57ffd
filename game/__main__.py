"""`python -m game` runs the same command line as `swingball`."""

from game.cli import main

raise SystemExit(main())
