#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Checks that includes point one way (ARCHITECTURE.md): engine → scheduler → workers → core,
# storage used by scheduler and engine, never by core or workers; proto by engine only.
# Prints every wrong-way include as FILE:LINE and exits 1 when there is one.
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Layer → the layers its files may include (besides its own).
ALLOWED = {
    "core": set(),
    "storage": {"core"},
    "workers": {"core"},
    "scheduler": {"core", "workers", "storage"},
    "proto": set(),
    "engine": {"core", "workers", "storage", "scheduler", "proto"},
    "tests": {"core", "workers", "storage", "scheduler", "proto", "engine", "tests"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def main() -> int:
    problems = []
    for layer, allowed in ALLOWED.items():
        for path in sorted((ROOT / layer).rglob("*")):
            if path.suffix not in (".h", ".cpp") or not path.is_file():
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                target = match.group(1).split("/", 1)[0]
                if target in ALLOWED and target != layer and target not in allowed:
                    problems.append(f"{path.relative_to(ROOT)}:{number}: {layer} must not include {match.group(1)}")
    for p in problems:
        print(p)
    print(f"layering: {len(problems)} wrong-way include(s)" if problems else "layering: every include points one way")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
