"""Runs a command and passes only if it exits 0 AND its output matches a regular expression.

    run_expect.py REGEX -- COMMAND [ARGS...]

CTest's PASS_REGULAR_EXPRESSION alone ignores the exit code, so a command that printed the
expected lines and then failed would pass; this checks both (the output is echoed either way)."""
import re
import subprocess
import sys

if __name__ == "__main__":
    if len(sys.argv) < 4 or sys.argv[2] != "--":
        sys.exit("usage: run_expect.py REGEX -- COMMAND [ARGS...]")
    pattern, cmd = sys.argv[1], sys.argv[3:]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    sys.stdout.write(p.stdout)
    if p.returncode != 0:
        sys.exit(f"run_expect.py: {cmd[0]} exited {p.returncode}")
    if not re.search(pattern, p.stdout, re.DOTALL):
        sys.exit(f"run_expect.py: the output does not match {pattern!r}")
