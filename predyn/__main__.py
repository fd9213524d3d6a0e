import sys

from predyn.cli import main

sys.exit(main())
