from airlint.cli import run

run()
