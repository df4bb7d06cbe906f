import sys

from airlint.cli import main

sys.exit(main())
