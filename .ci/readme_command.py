"""Print one of the two commands of the README's Quick start block ('main' or 'test')."""

import re
import sys
from pathlib import Path

text = Path(__file__).resolve().parent.parent.joinpath("README.md").read_text()
section = text.split("## Quick start", 1)[1]
block = re.search(r"```[^\n]*\n(.*?)```", section, re.S).group(1)
commands = [line.strip() for line in block.splitlines() if line.strip()]
if len(commands) != 2:
    sys.exit(f"README Quick start must hold exactly two commands, found {len(commands)}")
print(commands[0] if sys.argv[1:] == ["main"] else commands[1])
