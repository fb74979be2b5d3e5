#!/usr/bin/env bash
# Rewrites assets/models/ from the vendor URDFs with egotwin-derive-model:
# the vendor's kinematics and inertia, geometry derived from the vendor's
# meshes by egotwin's own code (docs/models.md says how). The vendors'
# licence and notice files go beside each model, with a NOTICE of what was
# derived. Decompositions are kept in the decomposition cache, so a second
# run takes seconds.
#   scripts/derive-models.sh VENDOR_MODELS_DIR [BUILD_DIR]
set -euo pipefail
vendor=${1:?usage: scripts/derive-models.sh VENDOR_MODELS_DIR [BUILD_DIR]}
build=${2:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
derive="$build/egotwin-derive-model"
out="$root/assets/models"
for model in r1pro dg5f inspire; do
  rm -rf "$out/$model/meshes"
  mkdir -p "$out/$model/meshes"
done

# Budgets: visual triangles per link (the arms and torso are large and
# smooth, the fingers small), convex pieces per mesh and vertices per piece.
r1pro_cite="Galaxea R1 Pro, Rampantsen/GalaxeaManipSim @3fcaecc9, galaxea_sim/assets/r1_pro/new_robot.urdf (Apache-2.0)"
"$derive" "$vendor/galaxea_r1pro/r1pro_placeholder_base.urdf" --out "$out/r1pro/r1pro.urdf" \
  --cite "$r1pro_cite" --visual-triangles 400 \
  --drop left_gripper_link --drop right_gripper_link \
  --drop steer_motor_link1 --drop steer_motor_link2 --drop steer_motor_link3

dg5f_cite() { echo "Tesollo DG-5F, tesollodelto/dg5f_ros2 @a5922656, dg5f_description/urdf/dg5f_$1.urdf (BSD-3-Clause)"; }
inspire_cite() {
  echo "Inspire RH56 (Unitree), unitreerobotics/xr_teleoperate @d1510db0, assets/inspire_hand/inspire_hand_$1.urdf (Apache-2.0)"
}
# The palms get 48 pieces: their hollows (the DG-5F's thumb cradle, the
# Inspire's finger roots) hold other links' roots, and 16 pieces fill them;
# so does the Inspire thumb's proximal link, whose root sits in its base
# (the pieces of that root, wholly at x < 12 mm, are left out).
for side in right left; do
  if [ "$side" = right ]; then dg=rl; ins=R; else dg=ll; ins=L; fi
  "$derive" "$vendor/tesollo_dg5f/dg5f_$side.urdf" --out "$out/dg5f/dg5f_$side.urdf" \
    --model-path "$vendor/tesollo_dg5f" --cite "$(dg5f_cite $side)" --visual-triangles 150 --pieces "${dg}_dg_palm=48"
  "$derive" "$vendor/inspire_rh56_unitree/inspire_hand_$side.urdf" --out "$out/inspire/inspire_hand_$side.urdf" \
    --cite "$(inspire_cite $side)" --visual-triangles 200 --pieces "${ins}_hand_base_link=48" --pieces "${ins}_thumb_proximal=48" \
    --drop-pieces "${ins}_thumb_proximal:x<0.012"
done

# Licences and notices: the vendors' own files, and what we changed.
cp "$vendor/galaxea_r1pro/LICENSE" "$out/r1pro/LICENSE"
cp "$vendor/galaxea_r1pro/NOTICE" "$out/r1pro/NOTICE.vendor"
cp "$vendor/tesollo_dg5f/LICENSE" "$out/dg5f/LICENSE"
cp "$vendor/inspire_rh56_unitree/LICENSE" "$out/inspire/LICENSE"
notice() {  # FOLDER SOURCE...
  local folder=$1
  shift
  {
    echo "egotwin's embedded model, derived from:"
    for s in "$@"; do echo "  $s"; done
    echo
    echo "Changes (egotwin-derive-model, docs/models.md): the vendor's kinematics,"
    echo "limits and inertials are carried over unchanged; the geometry in meshes/"
    echo "is derived from the vendor's meshes (collision meshes as simplified convex"
    echo "pieces, visual meshes simplified); links named in scripts/derive-models.sh"
    echo "were removed. The vendor's licence is LICENSE in this folder."
  } >"$out/$folder/NOTICE"
}
notice r1pro "$r1pro_cite"
notice dg5f "$(dg5f_cite right)" "$(dg5f_cite left)"
notice inspire "$(inspire_cite right)" "$(inspire_cite left)"
du -sb "$out" | awk '{ printf "assets/models: %.2f MB\n", $1 / 1e6 }'
