import sys

from magsus.cli import main

sys.exit(main())
