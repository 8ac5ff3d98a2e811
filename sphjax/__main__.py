"""``python -m sphjax``: the sphjax command line."""

from sphjax._cli import main

raise SystemExit(main())
