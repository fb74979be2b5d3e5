#!/usr/bin/env bash
# make_venv.sh VENV: the peers' virtual environment (requirements.txt beside
# this script), made once; a finished one (its .complete marker) is kept.
set -euo pipefail
venv="$1"
here="$(cd "$(dirname "$0")" && pwd)"
if [[ -f "$venv/.complete" ]] && cmp -s "$here/requirements.txt" "$venv/.complete"; then
  exit 0
fi
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install -q --upgrade pip
"$venv/bin/pip" install -q -r "$here/requirements.txt"
cp "$here/requirements.txt" "$venv/.complete"
