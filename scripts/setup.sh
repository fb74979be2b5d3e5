#!/usr/bin/env bash
# Installs every Debian 12 package egotwin needs to build, test and benchmark.
# Idempotent: packages already present are left as they are. Run as root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev
  libbullet-dev libbullet-extras-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev libconsole-bridge-dev
  libassimp-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev
  # independent references for tests and benchmarks
  liborocos-kdl-dev libkdl-parser-dev libtinyxml-dev libfcl-dev
  # log importers (EgoDex HDF5) and their reference reader in tests
  libhdf5-dev python3-h5py
  # ROS 2 bags: .db3 (SQLite) and compressed MCAP chunks and messages (zstd, lz4)
  libsqlite3-dev libzstd-dev liblz4-dev
  # .npz archives (inflate) and the NumPy that writes the npy importer's test files
  zlib1g-dev python3-numpy
  # rendering: EGL + GL (Mesa llvmpipe where there is no GPU), OpenCV, levels of detail, video
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libopencv-core-dev libopencv-imgproc-dev libopencv-calib3d-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libmeshoptimizer-dev ffmpeg
  # the videos: FFmpeg's libraries (libsvtav1 and libx264 come with Debian's libavcodec)
  libavcodec-dev libavformat-dev libavutil-dev
  # the server (HTTP + WebSocket) and its test clients
  libcivetweb-dev curl python3-websockets
  # the replay and audit reference outputs the tests compare against are xz-compressed
  xz-utils
  # the Python package (pip install .: nanobind and scikit-build-core come from PyPI)
  python3-venv python3-dev
  # the fuzz targets (tests/fuzz, scripts/fuzz.sh): clang with libFuzzer and the sanitizers
  clang libclang-rt-14-dev
  # the Slurm job array's test (tests/scale_out/slurm_check.py): a one-node Slurm on loopback
  slurm-wlm munge
)

# Node.js runs hyparquet, the independent reader of our Parquet files in the
# tests. Many machines carry a Node.js of their own (with npm): Debian's only
# where there is none.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "setup.sh: run as root (it calls apt-get)" >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if (( ${#missing[@]} == 0 )); then
  echo "setup.sh: all ${#packages[@]} packages already installed"
else
  echo "setup.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The tests' Parquet readers (tests/support/node, hyparquet and parquet-wasm)
# into npm's cache, so that their `npm ci` into the build folder needs no
# network; the tests skip, saying why, without them.
readers="$(mktemp -d)"
cp "$(dirname "$0")"/../tests/support/node/package{,-lock}.json "$readers"/
if npm ci --prefix "$readers" --no-audit --no-fund >/dev/null 2>&1; then
  echo "setup.sh: the Parquet readers are in npm's cache"
else
  echo "setup.sh: could not cache the Parquet readers (their tests skip offline)" >&2
fi
rm -rf "$readers"
