"""Kinematics peer: Pinocchio's forward kinematics and frame Jacobians on
egotwin's compiled r1pro_tesollo (one URDF, `egotwin inspect --write-urdf`),
beside egotwin's FK time from the same run, and a check that both give the
same link poses.

Measured:

- fk.pinocchio_us: one pinocchio.forwardKinematics + updateFramePlacements
  (every joint and every link's frame, as egotwin's fk_us covers every link
  and frame), median over many calls from Python, each at a random q inside
  the limits (drawn before the clock, fixed seed);
- fk.pinocchio_jacobian_us: one computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)
  of the arm IK's tip link (right_arm_link7), the same way;
- fk.ours_us: egotwin-bench twin --json fk_us (C++, no Python in the loop);
- fk.check: Pinocchio's pose of every URDF link against `egotwin fk` at
  random configurations: the largest position (m) and rotation (rad)
  difference. Where the egotwin Python package is importable, its
  Robot.link_poses and link_jacobian are timed from Python as Pinocchio is
  (fk.ours_python_us, fk.ours_python_jacobian_us), the like-for-like figure.

Pinocchio's calls go through its Python binding, a fraction of a microsecond
each way: the figures are per call as a Python user sees them.
"""

from __future__ import annotations

import json
import math
import random
import time
from pathlib import Path

import peer_support as ps

CALLS = 20000
QUICK_CALLS = 2000
CHECK_CONFIGURATIONS = 4  # the neutral one and random ones
JACOBIAN_LINK = "right_arm_link7"
COORDINATE_LOG = "synthetic_tomato_sorting"  # any bundled log: its replay's header names the coordinates


def random_configurations(lower: list[float], upper: list[float], count: int, seed: int = 7) -> list[list[float]]:
    """count configurations uniform inside the limits (continuous joints: +-pi)."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        out.append([rng.uniform(max(lo, -math.pi), min(hi, math.pi)) for lo, hi in zip(lower, upper)])
    return out


def time_calls(fn, args: list) -> float:
    """Median wall time of fn(arg) in microseconds, one sample per call."""
    samples = []
    clock = time.perf_counter_ns
    for a in args:
        start = clock()
        fn(a)
        samples.append((clock() - start) / 1000.0)
    return ps.median(samples)


def pinocchio_figures(robot: ps.Robot, calls: int) -> tuple[dict, object, object]:
    """FK and Jacobian timings of Pinocchio on the compiled URDF."""
    import numpy as np
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(robot.urdf))
    data = model.createData()
    qs = [np.array(q) for q in random_configurations(list(model.lowerPositionLimit), list(model.upperPositionLimit),
                                                     calls)]

    def fk(q):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)

    tip = model.getFrameId(JACOBIAN_LINK, pin.BODY)

    def jacobian(q):
        pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)

    for q in qs[:100]:  # warm-up
        fk(q)
        jacobian(q)
    out = {"version": pin.__version__, "nq": model.nq, "frames": model.nframes,
           "fk_us": time_calls(fk, qs), "jacobian_us": time_calls(jacobian, qs), "calls": calls,
           "jacobian_frame": JACOBIAN_LINK, "fk_python_overhead_us": call_overhead_us(calls)}
    return out, model, data


def call_overhead_us(calls: int) -> float:
    """The same two FK calls on a one-joint model: what the Python binding
    and the clock cost per call, nearly all of it."""
    import numpy as np
    import pinocchio as pin

    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    model.addJointFrame(joint)
    data = model.createData()
    q = np.zeros(1)

    def fk(q):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)

    for _ in range(100):
        fk(q)
    return time_calls(fk, [q] * calls)


def coordinate_names(ctx: dict) -> list[str]:
    """egotwin's coordinate order (what `egotwin fk --q` takes): the joints of
    a replay's trajectory.csv header."""
    log = Path(ctx["assets"]) / "logs" / f"{COORDINATE_LOG}.jsonl"
    return ps.replay_targets(ctx, log, 0.01).joints


def ours_link_poses(ctx: dict, q: list[float]) -> dict[str, tuple[list[float], list[float]]]:
    """`egotwin fk --robot ROBOT --q ...`: link name -> (position, quaternion x y z w) in the root frame."""
    text = ps.run_tool([str(ctx["egotwin"]), "fk", "--robot", ps.ROBOT, "--q", ",".join(repr(v) for v in q)],
                       ps.egotwin_env(ctx))
    report = json.loads(text)
    links = report["links"]
    return {name: pose_of(p) for name, p in links.items()}


def pose_of(p) -> tuple[list[float], list[float]]:
    """(xyz, quaternion xyzw) from egotwin fk's pose object (or list)."""
    if isinstance(p, dict):
        xyz = p.get("xyz") or p.get("position") or p.get("p")
        quat = p.get("quat_xyzw") or p.get("quaternion") or p.get("q") or p.get("xyzw")
        return list(xyz), list(quat)
    return list(p[:3]), list(p[3:7])


def rotation_angle(quat_a: list[float], quat_b: list[float]) -> float:
    """The angle (rad) of the rotation between two unit quaternions (x y z w):
    2 atan2(|v|, |w|) of conj(a) * b, exact near zero where acos of the dot is not."""
    ax, ay, az, aw = quat_a
    bx, by, bz, bw = quat_b
    # conj(a) * b
    w = aw * bw + ax * bx + ay * by + az * bz
    x = aw * bx - ax * bw - ay * bz + az * by
    y = aw * by + ax * bz - ay * bw - az * bx
    z = aw * bz - ax * by + ay * bx - az * bw
    return 2 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def check_poses(ctx: dict, model, data, count: int) -> dict:
    """Pinocchio's link poses against egotwin fk's at count configurations."""
    import numpy as np
    import pinocchio as pin

    names = coordinate_names(ctx)
    idx_q = {model.names[j]: model.idx_qs[j] for j in range(1, model.njoints)}
    lower = [float(model.lowerPositionLimit[idx_q[n]]) for n in names]
    upper = [float(model.upperPositionLimit[idx_q[n]]) for n in names]
    configs = [[0.0] * len(names)] + random_configurations(lower, upper, count - 1, seed=11)
    worst_p, worst_r, links = 0.0, 0.0, 0
    for q_ours in configs:
        ours = ours_link_poses(ctx, q_ours)
        q = np.zeros(model.nq)
        for n, v in zip(names, q_ours):
            q[idx_q[n]] = v
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        links = 0
        for name, (xyz, quat) in ours.items():
            if not model.existFrame(name, pin.BODY):
                continue
            X = data.oMf[model.getFrameId(name, pin.BODY)]
            qx = pin.Quaternion(X.rotation)
            worst_p = max(worst_p, float(np.max(np.abs(X.translation - np.array(xyz)))))
            worst_r = max(worst_r, rotation_angle([qx.x, qx.y, qx.z, qx.w], quat))
            links += 1
    return {"configurations": len(configs), "links_compared": links, "max_position_difference_m": worst_p,
            "max_rotation_difference_rad": worst_r, "against": "egotwin fk"}


def ours_python_figures(calls: int) -> dict:
    """The egotwin Python package's FK and Jacobian timed as Pinocchio's are,
    where it is importable (docs/python.md: Robot.link_poses, link_jacobian)."""
    import numpy as np

    try:
        import egotwin
    except ImportError as e:
        return {"note": f"egotwin Python package not importable here ({e})"}
    robot = egotwin.Robot(robot=ps.ROBOT)
    qs = [np.array(q) for q in random_configurations(list(robot.q_lower), list(robot.q_upper), calls)]
    for q in qs[:100]:
        robot.link_poses(q)
    return {"fk_us": time_calls(robot.link_poses, qs),
            "jacobian_us": time_calls(lambda q: robot.link_jacobian(q, JACOBIAN_LINK, np.zeros(3)), qs)}


def run(ctx: dict) -> dict:
    """Pinocchio's figures, ours, the pose check and the ratios."""
    calls = QUICK_CALLS if ctx["quick"] else CALLS
    robot = ps.compiled_robot(ctx)
    pin_figures, model, data = pinocchio_figures(robot, calls)
    out: dict = {"robot": ps.ROBOT, "pinocchio": pin_figures, "pinocchio_us": pin_figures["fk_us"],
                 "pinocchio_jacobian_us": pin_figures["jacobian_us"]}
    try:
        twin = ps.bench_json(ctx, "twin")
        out["ours_us"] = twin["fk_us"]
        out["ours"] = {"fk_us": twin["fk_us"], "links": twin.get("links"), "dof": twin.get("dof"),
                       "source": "egotwin-bench twin --json fk_us"}
        if "vendor" in twin:
            out["ours"]["vendor_fk_us"] = twin["vendor"].get("fk_us")
        out["ratio_pinocchio_over_ours"] = ps.ratio(pin_figures["fk_us"], twin["fk_us"])
    except Exception as e:
        out["ours"] = {"error": f"{type(e).__name__}: {e}"}
    try:
        out["check"] = check_poses(ctx, model, data, 2 if ctx["quick"] else CHECK_CONFIGURATIONS)
    except Exception as e:
        out["check"] = {"error": f"{type(e).__name__}: {e}"}
    try:
        python = ours_python_figures(calls)
        out["ours_python"] = python
        if "fk_us" in python:
            out["ours_python_us"] = python["fk_us"]
            out["ours_python_jacobian_us"] = python["jacobian_us"]
            out["ratio_pinocchio_over_ours_python"] = ps.ratio(pin_figures["fk_us"], python["fk_us"])
    except Exception as e:
        out["ours_python"] = {"error": f"{type(e).__name__}: {e}"}
    return out


if __name__ == "__main__":
    ps.standalone(run, __doc__)
