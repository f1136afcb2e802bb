"""Print, check or write the README's parameter table, made from WalkParams (meltran_viz/param_docs.py).

python tools/param_table.py            # print the table
python tools/param_table.py --write    # put it into README.md between the params markers
python tools/param_table.py --check    # exit 1 if README.md's table is out of date
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from meltran_viz.param_docs import markdown_table  # noqa: E402

README = ROOT / "README.md"
START, END = "<!-- params:start (tools/param_table.py --write) -->", "<!-- params:end -->"


def readme_table(text: str) -> str:
    """The table between the markers of README.md ('' if the markers are missing)."""
    if START not in text or END not in text:
        return ""
    return text.split(START, 1)[1].split(END, 1)[0].strip()


def with_table(text: str, table: str) -> str:
    """README text with the block between the markers replaced by ``table``."""
    head, rest = text.split(START, 1)
    return f"{head}{START}\n{table}\n{END}{rest.split(END, 1)[1]}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help="write the table into README.md")
    parser.add_argument("--check", action="store_true", help="exit 1 if README.md's table is out of date")
    args = parser.parse_args()
    table = markdown_table()
    text = README.read_text(encoding="utf-8")
    if args.write:
        README.write_text(with_table(text, table), encoding="utf-8")
    elif args.check:
        if readme_table(text) != table:
            print("README.md's parameter table is out of date: python tools/param_table.py --write", file=sys.stderr)
            return 1
    else:
        print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
