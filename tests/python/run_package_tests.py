"""Runs the package's pytest suite in the venv that holds the package.

usage: run_package_tests.py PYTHON EGOTWIN_EXE TEST_FILE
Exits 77 (ctest: skipped) saying why where that venv or the package is absent.
"""
import os
import subprocess
import sys


def main() -> int:
    python, exe, tests = sys.argv[1:4]
    if not os.access(python, os.X_OK):
        print(f"skipped: no venv python at {python} (run scripts/python-envs.sh BUILD_DIR)")
        return 77
    probe = subprocess.run([python, "-c", "import egotwin, pytest"], capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"skipped: {python} cannot import egotwin and pytest:\n{probe.stderr}")
        return 77
    env = dict(os.environ, EGOTWIN_EXE=exe)
    return subprocess.call([python, "-m", "pytest", "-q", "-p", "no:cacheprovider", tests], env=env)


if __name__ == "__main__":
    sys.exit(main())
