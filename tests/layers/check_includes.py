#!/usr/bin/env python3
"""The include graph against docs/design.md (docs/design.md, "Layering").

Every `#include "folder/..."` of a source folder must be one its row of the table "What each
folder includes" names, and each name there must be used (the table stays true). A row names
folders as bare words; text in parentheses is a note, except a backticked `from -> to` there,
which allows that one include alone (a debt). The diagram above the table gives the floors,
top first: a row may name only folders on a lower floor, so an arrow up a floor (or across one)
fails here even if the table were edited to allow it, unless it is such a named debt.

Usage: check_includes.py SOURCE_DIR      (the tree)
       check_includes.py --self-test      (an arrow up a floor fails, even with the table edited)
"""
import os
import re
import sys

EXTS = (".hpp", ".cpp", ".h", ".cu", ".cuh")


def read_design(source):
    text = open(os.path.join(source, "docs", "design.md"), encoding="utf-8").read()
    layering = text[text.index("## Layering"):]
    layering = layering[:layering.index("\n## ", 4)]
    floors = []  # top first: each a set of folders
    for line in layering.splitlines():
        if not line.startswith("    "):
            continue
        names = re.match(r"\s+((?:[a-z]+/(?:\s+|$))+)", line)
        if names:
            floors.append(set(n.rstrip("/") for n in names.group(1).split()))
    rows = {}
    table = layering[layering.index("| folder | includes |"):]
    for line in table.splitlines()[2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        folder = cells[0].strip("`").rstrip("/")
        cell = "|".join(cells[1:]).replace("\\|", "|")
        notes = re.findall(r"\(([^()]*)\)", cell)
        bare = re.sub(r"\([^()]*\)", "", cell)
        words = set(re.findall(r"\b([a-z]+)\b", bare))
        debts = set()
        for note in notes:
            for a, b in re.findall(r"`([\w/.]+)\s*->\s*([\w/.]+)`", note):
                debts.add((a, b))
        rows[folder] = (words, debts)
    return floors, rows


def includes(source, folder):
    """(file, included path) for every quoted include of a podia folder in `folder`."""
    out = []
    for root, _, files in os.walk(os.path.join(source, folder)):
        for f in sorted(files):
            if not f.endswith(EXTS):
                continue
            path = os.path.join(root, f)
            rel = os.path.relpath(path, source)
            for line in open(path, encoding="utf-8", errors="replace"):
                m = re.match(r'\s*#\s*include\s+"([a-z_]+)/([^"]+)"', line)
                if m:
                    out.append((rel, m.group(1), m.group(1) + "/" + m.group(2)))
    return out


def check(source):
    floors, rows = read_design(source)
    floor_of = {f: i for i, names in enumerate(floors) for f in names}
    folders = set(rows)
    errors = []
    for folder, (words, debts) in sorted(rows.items()):
        if folder not in floor_of:
            errors.append(f"docs/design.md: {folder}/ has a row but no floor in the diagram")
            continue
        allowed = words & folders
        for name in sorted(allowed):
            if name in floor_of and floor_of[name] <= floor_of[folder]:
                errors.append(f"docs/design.md: {folder}/'s row names {name}/, which is not on a lower floor")
        used, used_debts = set(), set()
        for rel, target, inc in includes(source, folder):
            if target == folder or target not in folders:
                continue
            if (rel, inc) in debts:
                used_debts.add((rel, inc))
            elif target in allowed:
                used.add(target)
            else:
                errors.append(f"{rel}: includes {inc}, but docs/design.md's {folder}/ row does not name {target}/")
        for name in sorted(allowed - used):
            errors.append(f"docs/design.md: {folder}/'s row names {name}/, which no file of {folder}/ includes")
        for a, b in sorted(debts - used_debts):
            errors.append(f"docs/design.md: {folder}/'s row allows `{a} -> {b}`, which is no longer there")
    return floors, rows, errors


def self_test():
    """A two-floor house: kernels/ at the bottom, analysis/ above it."""
    import tempfile

    design = """# design

## Layering

    analysis/                measures
    kernels/                 physics

| folder | includes |
|---|---|
| `kernels/` | nothing |
| `analysis/` | kernels |

## Next
"""

    def house(design_text, files):
        d = tempfile.mkdtemp()
        os.makedirs(os.path.join(d, "docs"))
        open(os.path.join(d, "docs", "design.md"), "w").write(design_text)
        for path, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(d, path)), exist_ok=True)
            open(os.path.join(d, path), "w").write(text)
        return check(d)[2]

    down = {"analysis/a.hpp": '#include "kernels/k.hpp"\n', "kernels/k.hpp": "#pragma once\n"}
    up = dict(down, **{"kernels/k.hpp": '#include "analysis/a.hpp"\n'})
    cases = [
        ("a downward arrow passes", house(design, down), False),
        ("an arrow up a floor fails", house(design, up), True),
        ("a row that allows it fails on the floors", house(design.replace("| nothing |", "| analysis |"), up), True),
        ("a named debt passes", house(design.replace("| nothing |", "| (`kernels/k.hpp -> analysis/a.hpp`) |"), up), False),
        ("a row naming an unused folder fails", house(design, {"analysis/a.hpp": "#pragma once\n"}), True),
    ]
    bad = 0
    for what, errors, fails in cases:
        ok = bool(errors) == fails
        bad += not ok
        print(("ok    " if ok else "WRONG ") + what + (": " + "; ".join(errors) if errors else ""))
    return 1 if bad else 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    floors, rows, errors = check(sys.argv[1])
    for e in errors:
        print(e)
    print(f"{len(rows)} folders, {len(floors)} floors: " + ("ok" if not errors else f"{len(errors)} errors"))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
