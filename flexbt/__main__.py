import sys

from flexbt.cli import main

sys.exit(main())
