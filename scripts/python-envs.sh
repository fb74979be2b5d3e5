#!/usr/bin/env bash
# The Python environments in which the real LeRobot reads our exports
# (tests/python/, docs/datasets.md "Checked by LeRobot itself"):
#
#   BUILD_DIR/venvs/lerobot      Python 3.12, lerobot 0.6.1 (LeRobot v3.0)
#   BUILD_DIR/venvs/lerobot-v21  Python 3.11, lerobot 0.3.3 (LeRobot v2.1, what openpi reads)
#
# the one the package's tests run in (tests/python/test_package.py):
#
#   BUILD_DIR/venvs/egotwin      python3, the egotwin package (`pip install .`)
#                                from BUILD_DIR's own build, pytest, and Ray
#                                (its launcher egotwin.ray, tests/scale_out/)
#
# and the server's API fuzzing (tests/replay/server/schemathesis_check.py):
#
#   BUILD_DIR/venvs/api-tests    python3, schemathesis
#
# and the reader of our MCAP files (tests/replay/report/mcap_check.py):
#
#   BUILD_DIR/venvs/mcap-tests   python3, mcap
#
# and the writer of the ROS 2 bags the importer's test reads
# (tests/replay/log/rosbag_check.py):
#
#   BUILD_DIR/venvs/rosbag-tests python3, rosbags, mcap (its lz4-chunked files)
#
# Usage: scripts/python-envs.sh BUILD_DIR
# Idempotent: each venv holds a marker with the list it was built from and is
# left alone while that list is unchanged. A Python version that is missing is
# reported and its venv skipped (its tests then skip, saying why); a failed
# install removes the half-built venv and fails the script. Never touches the
# system Python. pip's cache lies in BUILD_DIR/pip-cache.
set -euo pipefail

if [[ $# -ne 1 ]]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
build_dir="$(mkdir -p "$1" && cd "$1" && pwd)"
venvs="$build_dir/venvs"
export PIP_CACHE_DIR="$build_dir/pip-cache"
export PIP_DISABLE_PIP_VERSION_CHECK=1
mkdir -p "$venvs"

# lerobot 0.6.1 pins torch<2.12, torchvision<0.27: it takes the torch
# 2.14.1 / torchvision 0.29.1 pair first and lerobot with --no-deps, then its
# [project] dependencies and [dataset] extra of pyproject.toml (tag v0.6.1)
# by hand, within its own pins. torchcodec is left out: its pin (<0.12) pairs
# with torch 2.11 at the newest, so LeRobot takes its own fallback decoder,
# PyAV (lerobot/utils/import_utils.py, get_safe_default_video_backend).
torch_pair=(torch==2.14.1 torchvision==0.29.1)
lerobot_v30=(
  "numpy>=2.0.0,<2.3.0" "opencv-python-headless>=4.9.0,<4.14.0" "Pillow>=10.0.0,<13.0.0"
  "einops>=0.8.0,<0.9.0" "draccus>=0.11.6,<0.12.0" "huggingface-hub>=1.6.0,<2.0.0"
  "requests>=2.32.0,<3.0.0" "gymnasium>=1.1.1,<2.0.0" "safetensors>=0.4.3,<1.0.0"
  "packaging>=24.2,<26.0" "termcolor>=2.4.0,<4.0.0" "tqdm>=4.66.0,<5.0.0"
  "cmake>=3.29.0.1,<4.2.0" "setuptools>=71.0.0,<82.0.0"
  # [dataset]
  "datasets>=4.8.0,<5.0.0" "pandas>=2.0.0,<3.0.0" "pyarrow>=21.0.0,<30.0.0"
  "av>=15.0.0,<16.0.0" "jsonlines>=4.0.0,<5.0.0"
  # the checkers' own: the ALOHA reference
  h5py
)

# lerobot 0.3.3 goes in as pinned (torch<2.8: torch 2.7.1, torchvision
# 0.22.1, torchcodec 0.5 and their CUDA 12 libraries, from PyPI). Not over
# torch 2.14.1: its PyAV path decodes with torchvision.io.VideoReader
# (lerobot/datasets/video_utils.py, tag v0.3.3), which torchvision 0.29 no
# longer has, and torchcodec<0.6 needs torch<2.8.
# The versions it resolved to are kept in tests/python/lerobot-v21-constraints.txt:
# the same every time, and no resolving.
lerobot_v21=("lerobot==0.3.3" h5py -c "$(cd "$(dirname "$0")/.." && pwd)/tests/python/lerobot-v21-constraints.txt")

# python_for VERSION: the interpreter for a Python minor version, or nothing.
python_for() {
  local v="$1" p
  for p in "${PYENV_ROOT:-$HOME/.pyenv}"/versions/"$v".*/bin/python"$v" "$(command -v "python$v" || true)"; do
    # pyenv's shims answer for versions they lack; ask the interpreter itself.
    if [[ -x "$p" ]] && "$p" -c "import sys; sys.exit(sys.version_info[:2] != tuple(map(int, '$v'.split('.'))))" 2>/dev/null; then
      echo "$p"
      return
    fi
  done
}

# install_over_torch DIR LEROBOT_VERSION PACKAGES...: the torch pair, lerobot
# without its dependencies, then PACKAGES.
install_over_torch() {
  local dir="$1" lerobot="$2"
  shift 2
  "$dir/bin/pip" install -q "${torch_pair[@]}" &&
    "$dir/bin/pip" install -q --no-deps "lerobot==$lerobot" &&
    "$dir/bin/pip" install -q "$@"
}

# install_pinned DIR PACKAGES...: as pip resolves them.
install_pinned() {
  local dir="$1"
  shift
  "$dir/bin/pip" install -q "$@"
}

# make_env NAME PYTHON_VERSION INSTALL ARGS...
make_env() {
  local name="$1" pyver="$2" install="$3"
  shift 3
  local dir="$venvs/$name"
  local spec="python $pyver; $install $*; ${torch_pair[*]}"
  if [[ -f "$dir/.egotwin-env" && "$(cat "$dir/.egotwin-env")" == "$spec" ]]; then
    echo "python-envs: $name is up to date ($dir)"
    return 0
  fi
  local python
  python="$(python_for "$pyver")"
  if [[ -z "$python" ]]; then
    echo "python-envs: no Python $pyver (pyenv or python$pyver on PATH): $name skipped, its tests skip"
    return 0
  fi
  local start=$SECONDS
  echo "python-envs: building $name with $python ($install $*)"
  rm -rf "$dir"
  if ! { "$python" -m venv "$dir" &&
         "$install" "$dir" "$@" &&
         "$dir/bin/python" -c "import lerobot, torch, av, h5py, pyarrow, datasets"; }; then
    echo "python-envs: building $name failed; removed $dir" >&2
    rm -rf "$dir"
    return 1
  fi
  echo "$spec" > "$dir/.egotwin-env"
  echo "python-envs: $name built in $((SECONDS - start)) s, $(du -sh "$dir" | cut -f1) on disk"
}

# The package, installed as `pip install .` does, but built in BUILD_DIR
# (scikit-build-core's build-dir) so that the core compiled there is reused:
# only the module is added. Its build requirements come first, without
# isolation, so that the nanobind the build folder is configured with stays.
package_env() {
  local dir="$venvs/egotwin" root
  root="$(cd "$(dirname "$0")/.." && pwd)"
  local start=$SECONDS
  if [[ ! -x "$dir/bin/python" ]]; then
    python3 -m venv "$dir" || return 1
  fi
  "$dir/bin/pip" install -q "nanobind==3.1.0" "scikit-build-core==1.2.1" "numpy>=1.21" "pytest>=7" "ray==2.60.0" ||
    return 1
  echo "python-envs: installing the egotwin package from $build_dir"
  "$dir/bin/pip" install -q --no-build-isolation --no-deps --force-reinstall \
    -C build-dir="$build_dir" -C cmake.define.EGOTWIN_BUILD_TESTS=ON \
    -C cmake.define.Python_EXECUTABLE="$dir/bin/python" "$root" || return 1
  "$dir/bin/python" -c "import egotwin" || return 1
  echo "python-envs: egotwin package installed in $((SECONDS - start)) s"
}

# tool_env NAME PACKAGES...: a venv of python3 with PACKAGES, rebuilt when the list changes.
tool_env() {
  local name="$1"
  shift
  local dir="$venvs/$name" spec="python3; $*"
  if [[ -f "$dir/.egotwin-env" && "$(cat "$dir/.egotwin-env")" == "$spec" ]]; then
    echo "python-envs: $name is up to date ($dir)"
    return 0
  fi
  rm -rf "$dir"
  if ! { python3 -m venv "$dir" && "$dir/bin/pip" install -q "$@"; }; then
    echo "python-envs: building $name failed; removed $dir" >&2
    rm -rf "$dir"
    return 1
  fi
  echo "$spec" > "$dir/.egotwin-env"
  echo "python-envs: $name built ($*)"
}

start=$SECONDS
status=0
tool_env api-tests "schemathesis==4.32.5" || status=1
tool_env mcap-tests "mcap==1.6.0" || status=1
tool_env rosbag-tests "rosbags==0.11.9" "mcap==1.6.0" || status=1
package_env || { echo "python-envs: installing the egotwin package failed" >&2; status=1; }
make_env lerobot 3.12 install_over_torch 0.6.1 "${lerobot_v30[@]}" || status=1
make_env lerobot-v21 3.11 install_pinned "${lerobot_v21[@]}" || status=1
echo "python-envs: done in $((SECONDS - start)) s"
exit $status
