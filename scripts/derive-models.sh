#!/usr/bin/env bash
# Rewrites assets/models/ from the vendor URDFs with egotwin-derive-model:
# the vendor's kinematics and inertia, egotwin's fitted geometry. The clips
# and splits are this project's modelling choices (docs/models.md says why).
#   scripts/derive-models.sh VENDOR_MODELS_DIR [BUILD_DIR]
set -euo pipefail
vendor=${1:?usage: scripts/derive-models.sh VENDOR_MODELS_DIR [BUILD_DIR]}
build=${2:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
derive="$build/egotwin-derive-model"
out="$root/assets/models"
mkdir -p "$out/r1pro" "$out/dg5f" "$out/inspire"

"$derive" "$vendor/galaxea_r1pro/r1pro_placeholder_base.urdf" --out "$out/r1pro/r1pro.urdf" \
  --cite "Galaxea R1 Pro, Rampantsen/GalaxeaManipSim @3fcaecc9, galaxea_sim/assets/r1_pro/new_robot.urdf (Apache-2.0)" \
  --drop left_gripper_link --drop right_gripper_link \
  --drop steer_motor_link1 --drop steer_motor_link2 --drop steer_motor_link3

# DG-5F: the palm is fitted below the knuckles (z < 62 mm; the knuckle
# housings go with the X_1 links) in two boxes split at z = 30 mm, and kept
# off the thumb's cradle and the little finger's side; the base stops at the
# palm; the thumb's 1_2 link and the little finger's fold link lose the parts
# of their meshes that sit inside the palm. Left is the right mirrored in y.
for side in right left; do
  if [ "$side" = right ]; then p=rl; s=1; else p=ll; s=-1; fi
  y() { awk -v s="$s" -v v="$1" 'BEGIN { printf "%g", s * v }'; }
  lt() { if [ "$s" = 1 ]; then echo "<$1"; else echo ">$(y "$1")"; fi; }
  gt() { if [ "$s" = 1 ]; then echo ">$1"; else echo "<$(y "$1")"; fi; }
  "$derive" "$vendor/tesollo_dg5f/dg5f_$side.urdf" --out "$out/dg5f/dg5f_$side.urdf" \
    --model-path "$vendor/tesollo_dg5f" \
    --cite "Tesollo DG-5F, tesollodelto/dg5f_ros2 @a5922656, dg5f_description/urdf/dg5f_$side.urdf (BSD-3-Clause)" \
    --clip "${p}_dg_palm:z<0.062" --split "${p}_dg_palm:z=0.03" \
    --clip "${p}_dg_palm:y$(lt 0.031)" --clip "${p}_dg_palm:y$(gt -0.036)" \
    --clip "${p}_dg_base:z<0.0698" \
    --clip "${p}_dg_1_2:y$(gt 0.014)" --clip "${p}_dg_5_1:z<0.036"
done

# Inspire: the palm is a box (it is long enough to pass for a capsule), its
# thumb-side face 3 to 5 mm in, clear of the thumb's proximal link in the open
# hand (mirrored in z on the left).
"$derive" "$vendor/inspire_rh56_unitree/inspire_hand_right.urdf" --out "$out/inspire/inspire_hand_right.urdf" \
  --cite "Inspire RH56 (Unitree), unitreerobotics/xr_teleoperate @d1510db0, assets/inspire_hand/inspire_hand_right.urdf (Apache-2.0)" \
  --box R_hand_base_link --clip "R_hand_base_link:z>-0.023" --clip "R_hand_base_link:x>-0.022" --clip "R_thumb_proximal:x>0.012"
"$derive" "$vendor/inspire_rh56_unitree/inspire_hand_left.urdf" --out "$out/inspire/inspire_hand_left.urdf" \
  --cite "Inspire RH56 (Unitree), unitreerobotics/xr_teleoperate @d1510db0, assets/inspire_hand/inspire_hand_left.urdf (Apache-2.0)" \
  --box L_hand_base_link --clip "L_hand_base_link:z<0.023" --clip "L_hand_base_link:x>-0.022" --clip "L_thumb_proximal:x>0.012"
