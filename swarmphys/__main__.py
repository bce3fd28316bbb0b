import sys

from swarmphys.cli.main import main

sys.exit(main())
