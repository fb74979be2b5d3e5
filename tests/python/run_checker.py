"""Runs a checker under a LeRobot venv's Python, or skips (exit 77) saying
why when that venv is absent.

  python run_checker.py VENV_PYTHON SCRIPT ARGS...

The venvs come from scripts/python-envs.sh BUILD_DIR; their paths are the
CMake cache variables EGOTWIN_LEROBOT_PYTHON and EGOTWIN_LEROBOT_V21_PYTHON.
"""

import os
import subprocess
import sys
from pathlib import Path


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    python, script = sys.argv[1], Path(sys.argv[2])
    if not os.path.exists(python):
        print(f"SKIP: {python} not found: build the LeRobot venvs with scripts/python-envs.sh BUILD_DIR")
        sys.exit(77)
    env = dict(os.environ, PYTHONPATH=str(script.parent), HF_HUB_OFFLINE="1", PYTHONUNBUFFERED="1")
    sys.exit(subprocess.run([python, str(script), *sys.argv[3:]], env=env).returncode)


if __name__ == "__main__":
    main()
