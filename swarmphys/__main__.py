import sys

from swarmphys.cli import main

sys.exit(main())
