// The settings of pose repair (twin/pose_repair.h), apart from the solver
// so that a hand map can carry them (a `repair:` block, docs/hand-maps.md)
// without the collision code.
#pragma once

namespace egotwin::twin {

struct PoseRepairOptions {
  double margin = 0.0002;        // m: the clearance a repair aims for (linearisation errors eat into it)
  double allowed_depth = 0.001;  // m: a pose whose pairs overlap less is left as it is
  double tolerance = 1e-4;       // m: a repair is done once no pair is deeper than this (or the best step is kept)
  double smoothness = 0.1;       // the pull toward the previous repaired pose, per unit joint weight
  double activation = 0.003;     // m: pairs closer than margin + this enter the QP
  int max_iterations = 20;       // linearisations
  double step = 0.15;            // rad (m): the most a coordinate moves per linearisation (a trust region)
  int max_sweeps = 400;          // Hildreth sweeps per QP
};

}  // namespace egotwin::twin
