#!/usr/bin/env python3
"""Runs every command block of README.md and docs/*.md, so the documents cannot drift.

A command block is a fenced block whose info string is `sh` (or `bash`). Each runs alone, with
`bash -eo pipefail`, in a fresh scratch folder that stands in for the repository root: `build`
there is this build's folder and `examples` the source's, and this build's `podia` comes first
on PATH. A block that fails fails the test, naming its file and line.

A block too slow or too intrusive for the suite (a full build, the whole study, a Slurm script)
is marked in its document: the last non-blank line before its fence is
`<!-- not run: why -->`. Only marked blocks are skipped, and every skip is reported; a marker
with no command block after it is an error. Blocks that use the Python module (`build/python`)
are skipped, and counted, only when this build has no module (`--no-python`). Blocks in other
languages (`text`, `toml`, `python`, ...) are shown, not run. Every relative link must name a
file of the repository.

A block may show what it prints: after a comment line `# prints:`, each comment line `#   TEXT`
is a line the block's output must hold (spaces collapsed), so quoted figures cannot drift.

Usage: run_blocks.py --source SRC --build BUILD [--no-python] [--timeout S] [--list]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

LINK = re.compile(r"\]\(([^)\s]+)\)")
MARK = re.compile(r"^<!--\s*not run:\s*(.+?)\s*-->\s*$")
FENCE = re.compile(r"^(`{3,})\s*([A-Za-z0-9_+-]*)")
RUN_LANGS = {"sh", "bash"}


def blocks(path):
    """(line, lang, text, marker or None) for every fenced block of a Markdown file."""
    lines = path.read_text(encoding="utf-8").splitlines()
    out, i, last = [], 0, None  # last: the last non-blank line outside a block
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            if lines[i].strip():
                last = lines[i]
            i += 1
            continue
        fence, lang, start = m.group(1), m.group(2).lower(), i + 1
        i += 1
        body = []
        while i < len(lines) and not lines[i].startswith(fence):
            body.append(lines[i])
            i += 1
        i += 1  # the closing fence
        mark = MARK.match(last.strip()) if last else None
        out.append((start, lang, "\n".join(body) + "\n", mark.group(1) if mark else None))
        last = None
    return out


def expected_lines(text):
    """The `#   TEXT` lines after a `# prints:` line of a block, spaces collapsed."""
    out, on = [], False
    for line in text.splitlines():
        st = line.strip()
        if st == "# prints:":
            on = True
        elif on and st.startswith("#"):
            out.append(" ".join(st[1:].split()))
        else:
            on = False
    return [l for l in out if l]


def stray_markers(path):
    """Lines of markers that no command block follows."""
    lines = path.read_text(encoding="utf-8").splitlines()
    bad = []
    for n, line in enumerate(lines):
        if MARK.match(line.strip()):
            nxt = next((l for l in lines[n + 1:] if l.strip()), "")
            m = FENCE.match(nxt)
            if not m or m.group(2).lower() not in RUN_LANGS:
                bad.append(n + 1)
    return bad


def broken_links(path, src):
    """Relative links of a Markdown file (outside code blocks) whose target is not in the
    repository: a document may link only to files of the repository."""
    bad, in_block = [], False
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if FENCE.match(line):
            in_block = not in_block
            continue
        if in_block:
            continue
        for target in LINK.findall(line):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue  # a URL, or a heading of this page
            file = (path.parent / target.split("#")[0]).resolve()
            if not file.exists() or src not in file.parents:
                bad.append((n, target))
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--source", required=True, type=Path)
    ap.add_argument("--build", required=True, type=Path)
    ap.add_argument("--no-python", action="store_true", help="this build has no Python module")
    ap.add_argument("--timeout", type=float, default=120, help="seconds a block may take")
    ap.add_argument("--list", action="store_true", help="list the blocks, run nothing")
    a = ap.parse_args()
    src, build = a.source.resolve(), a.build.resolve()
    docs = [src / "README.md"] + sorted((src / "docs").glob("*.md"))

    env = dict(os.environ)
    env["PATH"] = f"{build / 'apps'}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MPLBACKEND", "Agg")
    env["PODIA_MPI"] = "0"  # one process, whatever launched ctest

    ran, marked, no_python, failed, errors = [], [], [], [], []
    total = time.monotonic()
    for doc in docs:
        rel = doc.relative_to(src)
        for n, target in broken_links(doc, src):
            errors.append(f"{rel}:{n}: link to '{target}', which is not a file of the repository")
        for n in stray_markers(doc):
            errors.append(f"{rel}:{n}: a 'not run' marker with no sh block after it")
        for line, lang, text, mark in blocks(doc):
            if lang not in RUN_LANGS:
                continue
            where = f"{rel}:{line}"
            if mark is not None:
                marked.append(f"{where} ({mark})")
                continue
            if a.no_python and "build/python" in text:
                no_python.append(where)
                continue
            if a.list:
                print(f"{where}: would run")
                continue
            with tempfile.TemporaryDirectory(prefix="podia_docs_") as tmp:
                root = Path(tmp)
                (root / "build").symlink_to(build, target_is_directory=True)
                (root / "examples").symlink_to(src / "examples", target_is_directory=True)
                t0 = time.monotonic()
                try:
                    p = subprocess.run(["bash", "-eo", "pipefail", "-c", text], cwd=root, env=env,
                                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                       timeout=a.timeout)
                    rc, log = p.returncode, p.stdout
                except subprocess.TimeoutExpired as e:
                    out = e.stdout
                    rc, log = "timeout", out.decode(errors="replace") if isinstance(out, bytes) else (out or "")
                dt = time.monotonic() - t0
            missing = [l for l in expected_lines(text) if l not in " ".join(log.split())] if rc == 0 else []
            if rc == 0 and missing:
                rc = "output differs from the block's '# prints:' lines"
                log += "\nmissing: " + "\nmissing: ".join(missing)
            if rc == 0:
                ran.append(where)
                print(f"{where}: ok ({dt:.1f} s)")
            else:
                failed.append(where)
                tail = "\n".join(log.splitlines()[-30:])
                print(f"{where}: FAILED ({rc}, {dt:.1f} s)\n--- block ---\n{text}--- output (tail) ---\n{tail}\n")

    for e in errors:
        print(e)
    print(f"docs: {len(ran)} blocks ran, {len(failed)} failed, {len(marked)} skipped as marked 'not run'"
          + (f", {len(no_python)} skipped (no Python module in this build)" if no_python else "")
          + f"; {time.monotonic() - total:.1f} s")
    for m in marked:
        print(f"  not run: {m}")
    for m in no_python:
        print(f"  no Python module: {m}")
    return 1 if failed or errors else 0


if __name__ == "__main__":
    sys.exit(main())
