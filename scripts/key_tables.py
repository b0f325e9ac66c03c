#!/usr/bin/env python3
"""scenes/README.md's key tables are `gearsim keys TABLE` (the schema, sim/scenario/schema.cc):
each sits between `<!-- keys TABLE -->` and `<!-- /keys -->`.

    scripts/key_tables.py GEARSIM --check   exit 1 naming each table that differs (ctest KeyTables)
    scripts/key_tables.py GEARSIM --write   rewrite the tables from the schema
"""

import re
import subprocess
import sys

README = "scenes/README.md"
BLOCK = re.compile(r"(<!-- keys (\S+) -->\n)(.*?)(<!-- /keys -->)", re.S)


def table(gearsim, name):
    return subprocess.run([gearsim, "keys", name], capture_output=True, text=True,
                          check=True).stdout


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ("--check", "--write"):
        sys.exit(__doc__)
    gearsim, mode = sys.argv[1], sys.argv[2]
    with open(README) as f:
        text = f.read()
    stale = []

    def remake(m):
        made = table(gearsim, m.group(2))
        if m.group(3) != made:
            stale.append(m.group(2))
        return m.group(1) + made + m.group(4)

    made = BLOCK.sub(remake, text)
    names = [m.group(2) for m in BLOCK.finditer(text)]
    listed = subprocess.run([gearsim, "keys"], capture_output=True, text=True, check=True).stdout
    missing = [t for t in re.findall(r"^## (\S+)$", listed, re.M) if t not in names]
    if mode == "--write":
        with open(README, "w") as f:
            f.write(made)
    for name in stale:
        print(f"{README}: the table {name} differs from `gearsim keys {name}`")
    for name in missing:
        print(f"{README}: no block for the table {name}")
    if mode == "--check" and (stale or missing):
        print(f"remake them with: python3 scripts/key_tables.py build/gearsim --write")
        sys.exit(1)
    print(f"{README}: {len(names)} key tables {'written' if mode == '--write' else 'as the schema makes them'}")


if __name__ == "__main__":
    main()
