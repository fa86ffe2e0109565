#!/usr/bin/env python3
"""Runs every ```python block of docs/python.md, each alone in a fresh interpreter and a scratch
folder, so its snippets stay self-contained and cannot rot (issue 33). A block of `>>>` lines
shows a session's output and is not run; a block after `<!-- not run: why -->` is skipped and
counted. A block that fails fails the test, naming its line.

Usage: run_python_blocks.py DOC [--timeout S]   (PYTHONPATH must reach the module)
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

FENCE = re.compile(r"^(`{3,})\s*([A-Za-z0-9_+-]*)")
MARK = re.compile(r"^<!--\s*not run:\s*(.+?)\s*-->\s*$")


def blocks(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    out, i, last = [], 0, None
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            if lines[i].strip():
                last = lines[i]
            i += 1
            continue
        fence, lang, start = m.group(1), m.group(2), i + 1
        j = start
        while j < len(lines) and not lines[j].startswith(fence):
            j += 1
        mark = MARK.match(last or "")
        out.append((start, lang, "\n".join(lines[start:j]) + "\n", mark.group(1) if mark else None))
        last, i = None, j + 1
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("doc")
    ap.add_argument("--timeout", type=float, default=180)
    a = ap.parse_args()
    doc = Path(a.doc)
    ran = skipped = shown = 0
    failed = []
    env = dict(os.environ, MPLBACKEND="Agg")
    for line, lang, text, mark in blocks(doc):
        if lang != "python":
            continue
        if text.lstrip().startswith(">>>"):
            shown += 1
            continue
        if mark:
            skipped += 1
            print(f"{doc.name}:{line}: skipped ({mark})")
            continue
        with tempfile.TemporaryDirectory() as tmp:
            p = subprocess.run([sys.executable, "-c", text], cwd=tmp, env=env, capture_output=True, text=True,
                               timeout=a.timeout)
        ran += 1
        if p.returncode != 0:
            failed.append(line)
            print(f"{doc.name}:{line}: FAILED\n{text}{p.stdout}{p.stderr}")
        else:
            print(f"{doc.name}:{line}: ok")
    print(f"{ran} python blocks ran, {len(failed)} failed, {skipped} skipped, {shown} sessions shown")
    return 1 if failed or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
