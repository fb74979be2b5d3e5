#!/usr/bin/env bash
# Rewrites assets/models/{dg5f,inspire}/poses.yaml: `fist` and `pinch`
# found on the embedded geometry by egotwin-find-hand-poses (docs/models.md),
# the joints and their directions taken from the current files.
#   scripts/find-poses.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
find="$build/egotwin-find-hand-poses"
models="$root/assets/models"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# poses HAND_URDF POSES PALM THUMB INDEX FINGER... > entries
poses() {
  local urdf=$1 file=$2 palm=$3 thumb=$4 index=$5
  shift 5
  local args=()
  for f in "$@"; do args+=(--finger "$f"); done
  "$find" "$urdf" --poses "$file" --palm "$palm" --thumb "$thumb" --index "$index" "${args[@]}"
}
# merge HEADER RIGHT LEFT OUT: both sides' entries under one fist and one pinch
merge() {
  python3 - "$@" <<'PY'
import sys
header, right, left, out = sys.argv[1:]
def entries(path):
    got, name = {}, None
    for line in open(path):
        if not line.startswith(' '): name = line.strip().rstrip(':'); got[name] = []
        else: got[name].append(line)
    return got
r, l = entries(right), entries(left)
with open(out, 'w') as f:
    f.write(open(header).read())
    f.write('open: {}\n')
    for name in ('fist', 'pinch'):
        f.write(name + ':\n' + ''.join(r[name]) + ''.join(l[name]))
PY
}

dg=$models/dg5f
for s in r l; do
  poses "$dg/dg5f_$([ $s = r ] && echo right || echo left).urdf" "$dg/poses.yaml" ${s}l_dg_palm \
    ${s}l_dg_1_4,${s}l_dg_1_tip ${s}l_dg_2_4,${s}l_dg_2_tip \
    ${s}l_dg_2_4,${s}l_dg_2_tip ${s}l_dg_3_4,${s}l_dg_3_tip ${s}l_dg_4_4,${s}l_dg_4_tip ${s}l_dg_5_4,${s}l_dg_5_tip \
    >"$tmp/dg5f_$s.yaml"
done
cat >"$tmp/dg5f_header" <<'TXT'
# Known poses of the embedded DG-5F, joint angles in rad (both sides; joints
# not named stay at 0), found on the embedded geometry by
# scripts/find-poses.sh (docs/models.md); tests/twin/embedded_models_test.cc
# checks them. Fist: each finger curled toward its limits until its tip
# touches the palm (the little finger reaches its limits first). Pinch: the
# index curled onto the thumb's tip. The left hand's thumb joints and 5_1
# turn the other way (mirrored axes).
TXT
merge "$tmp/dg5f_header" "$tmp/dg5f_r.yaml" "$tmp/dg5f_l.yaml" "$dg/poses.yaml"

ins=$models/inspire
for s in R L; do
  poses "$ins/inspire_hand_$([ $s = R ] && echo right || echo left).urdf" "$ins/poses.yaml" ${s}_hand_base_link \
    ${s}_thumb_distal ${s}_index_intermediate \
    ${s}_index_intermediate ${s}_middle_intermediate ${s}_ring_intermediate ${s}_pinky_intermediate >"$tmp/ins_$s.yaml"
done
cat >"$tmp/ins_header" <<'TXT'
# Known poses of the embedded Inspire hand, actuated joints in rad (mimic
# joints follow; joints not named stay at 0), found on the embedded geometry
# by scripts/find-poses.sh (docs/models.md); tests/twin/embedded_models_test.cc
# checks them. Fist: the four fingers curled until their tips touch the
# palm. Pinch: the index curled onto the thumb's tip.
TXT
merge "$tmp/ins_header" "$tmp/ins_R.yaml" "$tmp/ins_L.yaml" "$ins/poses.yaml"
