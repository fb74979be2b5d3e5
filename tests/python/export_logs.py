"""The exports the LeRobot checkers read: the first 2 s of every bundled log,
written by the built `egotwin export` as LeRobot v2.1, LeRobot v3.0 (where
the binary has that writer) and ALOHA HDF5.

  python export_logs.py EGOTWIN OUT_DIR LOGS_DIR [CHECKER_PYTHON...]

Writes OUT_DIR/lerobot-v21, OUT_DIR/lerobot-v30 (only where `--format
lerobot-v2.1` exists, i.e. `--format lerobot` is v3.0) and OUT_DIR/aloha,
each anew. Exits 77 (skipped) when none of the CHECKER_PYTHONs exists: no
checker would read them.
"""

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

SECONDS = 2


def export(egotwin, logs, fmt, out):
    shutil.rmtree(out, ignore_errors=True)
    start = time.monotonic()
    cmd = [egotwin, "export", *map(str, logs), "--duration", str(SECONDS), "--format", fmt, "--out", str(out)]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({run.returncode}):\n{run.stdout}{run.stderr}")
    print(f"--format {fmt}: {out} in {time.monotonic() - start:.1f} s")


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    egotwin, out, logs_dir = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    pythons = sys.argv[4:]
    if pythons and not any(os.path.exists(p) for p in pythons):
        print(f"SKIP: no LeRobot venv ({', '.join(pythons)}); build them with scripts/python-envs.sh BUILD_DIR")
        sys.exit(77)
    logs = sorted(logs_dir.glob("*.jsonl"))
    if not logs:
        sys.exit(f"no logs in {logs_dir}")
    out.mkdir(parents=True, exist_ok=True)
    formats = subprocess.run([egotwin, "export", "--help"], capture_output=True, text=True).stdout
    if "lerobot-v2.1" in formats:
        export(egotwin, logs, "lerobot-v2.1", out / "lerobot-v21")
        export(egotwin, logs, "lerobot", out / "lerobot-v30")
    else:  # `--format lerobot` is still v2.1; the v3.0 checker converts it
        export(egotwin, logs, "lerobot", out / "lerobot-v21")
        shutil.rmtree(out / "lerobot-v30", ignore_errors=True)
    export(egotwin, logs, "aloha", out / "aloha")


if __name__ == "__main__":
    main()
