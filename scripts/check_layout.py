#!/usr/bin/env python3
"""The house rules the code keeps (docs/architecture.md), checked:

- includes go one way down the stack: a folder includes only itself and
  the folders below it;
- no source file in twin/, retarget/, render/, replay/ over 700 lines;
- no function over 120 lines (a definition that starts at column 0 with
  `) {` or `) const {` and ends at the next `}` at column 0; tables are
  initialisers, not functions, and are not counted).

Prints each breach with file and line and exits 1 if there is any.
Usage: check_layout.py [SOURCE_ROOT]
"""
import pathlib
import re
import sys

# folder -> the folders its files may include (itself always)
ALLOWED = {
    "twin/geometry": [],
    "twin": ["twin/geometry"],
    "retarget": ["twin"],
    "render": ["twin", "retarget"],
    "replay/log": ["twin", "retarget"],
    "replay/pipeline": ["replay/log", "twin", "retarget"],
    "replay/report": ["replay/pipeline", "replay/log", "twin", "retarget"],
    "replay/dataset": ["replay/pipeline", "replay/log", "twin", "retarget", "render"],
    "replay/commands": ["replay/report", "replay/dataset", "replay/pipeline", "replay/log", "twin", "retarget",
                        "render"],
    "replay/server": ["replay/commands", "replay/report", "replay/dataset", "replay/pipeline", "replay/log", "twin",
                      "retarget", "render"],
    "replay/cli": ["replay/server", "replay/commands", "replay/report", "replay/dataset", "replay/pipeline",
                   "replay/log", "twin", "retarget", "render"],
    "replay/python": ["replay/commands", "replay/report", "replay/dataset", "replay/pipeline", "replay/log", "twin",
                      "retarget", "render"],
}
MAX_FILE_LINES = 700
MAX_FUNCTION_LINES = 120
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
OPENS_BODY = re.compile(r"\)( const)?( override)?( noexcept)?( -> [\w:<>]+)? \{$")


def folder_of(path: str) -> str:
    """The most specific ALLOWED key that path lies in."""
    best = ""
    for key in ALLOWED:
        if (path.startswith(key + "/")) and len(key) > len(best):
            best = key
    return best


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    breaches = []
    for top in ("twin", "retarget", "render", "replay"):
        for f in sorted((root / top).rglob("*")):
            if f.suffix not in (".h", ".cc"):
                continue
            rel = f.relative_to(root).as_posix()
            here = folder_of(rel)
            lines = f.read_text(encoding="utf-8").split("\n")
            if len(lines) - 1 > MAX_FILE_LINES:
                breaches.append(f"{rel}: {len(lines) - 1} lines (at most {MAX_FILE_LINES})")
            start = None
            decl = None  # the line a column-0 declaration began on
            for n, line in enumerate(lines, 1):
                m = INCLUDE.match(line)
                if m:
                    target = folder_of(m.group(1))
                    if target and target != here and target not in ALLOWED.get(here, []):
                        breaches.append(f"{rel}:{n}: includes {m.group(1)}, above {here}/ in the stack")
                if start is None:
                    if line[:1].isalpha() and not line.startswith(("namespace", "struct", "class", "enum", "extern",
                                                                       "template", "using", "static_assert")):
                        decl = n
                    if decl is not None and OPENS_BODY.search(line):
                        between = lines[decl - 1:n - 1]
                        if not any(";" in b or "{" in b for b in between):
                            start = decl
                        decl = None
                    elif decl is not None and (";" in line or line.endswith("{")):
                        decl = None
                elif line == "}":
                    if n - start + 1 > MAX_FUNCTION_LINES:
                        breaches.append(f"{rel}:{start}: function of {n - start + 1} lines (at most {MAX_FUNCTION_LINES})")
                    start = None
    for b in breaches:
        print(b)
    print(f"check_layout: {len(breaches)} breach(es)")
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
