"""Physics peers: PyBullet and MuJoCo replaying the joint-target streams that
egotwin-bench replay steps through, on the same robot, beside egotwin's own
figures measured in the same run.

What is measured, per log (the logs egotwin-bench replay covers, the first
4 s of each; 1 s with --quick):

- realtime_factor: simulated seconds / wall seconds of the stepping loop
  (loading, model building and contact bookkeeping outside the clock): per
  100 Hz frame the frame's targets are set, 10 physics steps of 1 ms run and
  the achieved joint values are read back, as egotwin's replay does;
- tracking_error: achieved - target (rad), rms and max per group (arms and
  hands) and `rms_rad` over all of them, so a reader sees that every engine
  did the same job; `contacts_per_frame` (PyBullet: contact points, several
  per touching pair; MuJoCo: contacts, one per touching primitive pair) and,
  `contact_pairs_outside_filter` (0 when the pair filter held).

ours and MuJoCo run twice, alternating (once with --quick), and each log
keeps its best pass (`realtime_factor_runs` lists them all): the machine is
shared, and a pass's figure moves by up to 2x with the load beside it.
PyBullet, over a minute a pass and far behind, runs once.

The setup, the same for all where the engines allow it:

- the robot: egotwin's compiled r1pro_tesollo written as one URDF
  (`egotwin inspect --write-urdf`), fixed base, each engine's own importer;
- the targets: the replay's per-frame joint targets (trajectory.csv of
  `egotwin replay --no-physics`), clamped to the joint limits as egotwin's
  World does; the engine starts at rest at the first frame's targets;
- hand self-contact on, restricted to egotwin's pairs (`self_contact_pairs`
  of `egotwin inspect --json`): the links of one hand, not of one rigid body
  or two bodies joined by a joint; nothing else collides;
- gravity: egotwin runs with gravity and cancels it with joint torques
  outside the effort caps (WorldOptions::gravity_compensation). For a
  fixed-base robot those torques equal gravity's generalized force at the
  current q, so gravity plus that compensation is the same dynamics as no
  gravity. PyBullet has no built-in compensation: it runs without gravity
  (the same dynamics, at no cost to it; `gravity_compensated` shows what
  paying for it through PyBullet's API, calculateInverseDynamics and
  TORQUE_CONTROL every step, costs). MuJoCo runs with gravity and its own
  compensation, body `gravcomp` 1, a passive force outside the actuators'
  force ranges;
- PD: PyBullet's POSITION_CONTROL is the velocity-level PD egotwin's
  WorldOptions describe (positionGain 0.05, velocityGain 1.0, force = the
  URDF effort, maxVelocity = the URDF velocity; egotwin's motor_rows
  variant is exactly this); Bullet's solver with egotwin's settings (100
  iterations, residual 1e-8, contact breaking threshold 5 mm). MuJoCo's
  position actuators are force-level servos, so no gains are "the same":
  each joint gets kp = M0 * w^2 (M0: MuJoCo's dof_M0, the joint's inertia at
  qpos0), critically damped (dampratio 1), force range = the URDF effort;
  MuJoCo's default solver (Newton). The headline uses w = 300 rad/s with
  the implicitfast integrator, the servo whose tracking error comes closest
  to egotwin's (the arms within a few mrad of it); `default_integrator` is
  MuJoCo's default Euler integrator with w = 100 rad/s, the stiffest servo
  it keeps stable here (at 200 the fingers diverge), which tracks several
  times worse than egotwin and so meets fewer contacts. MuJoCo has no joint
  velocity limit.

egotwin's figures are egotwin-bench replay's (`<log>.default`, the shipping
settings, and `<log>.motor_rows`, the formulation PyBullet uses), in the same
run. egotwin's clock also covers its teleop step (hand maps, arm IK, wrist
FK) every frame, which the peers do not do: the comparison favours the peers.
"""

from __future__ import annotations

import math
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import peer_support as ps

# The bundled logs, all of which egotwin-bench replay measures
# (tests/bench/replay_bench.cc), and how much of each it steps through.
LOGS = ("synthetic_hand_exercise", "synthetic_tomato_sorting", "synthetic_boxing", "synthetic_packaging")
# egotwin-bench replay's variants reported beside the peers, where it has them
# for a log: the default, Bullet's own contact rows for the hands' contacts,
# and the motor-row PD (the formulation PyBullet's POSITION_CONTROL uses).
OURS_VARIANTS = ("default", "bullet_self_contact", "motor_rows")
SECONDS = 4.0
QUICK_SECONDS = 1.0
REPEATS = 2  # passes of ours and MuJoCo (1 with --quick)

# egotwin's WorldOptions (twin/bullet_world.h) and Bullet constants
# (twin/bullet_world.cc).
PHYSICS_HZ = 1000.0
POSITION_GAIN = 0.05
VELOCITY_GAIN = 1.0
SOLVER_ITERATIONS = 100
SOLVER_RESIDUAL = 1e-8
CONTACT_BREAKING_THRESHOLD = 0.005  # m
DEFAULT_EFFORT = 20.0               # N m or N, where the URDF gives none
DEFAULT_VELOCITY = 5.0              # rad/s or m/s
GRAVITY = -9.81

# MuJoCo's servos: natural frequency (rad/s) and integrator per variant,
# and the damping ratio. Integrators:
# https://mujoco.readthedocs.io/en/stable/computation/index.html#numerical-integration
MUJOCO_HEADLINE = (300.0, "implicitfast")
MUJOCO_DEFAULT_INTEGRATOR = (100.0, "euler")
MUJOCO_DAMPRATIO = 1.0


@dataclass
class Case:
    """One robot and the target streams every engine replays."""

    robot: ps.Robot
    trajectories: list[ps.Trajectory]


def load_case(ctx: dict) -> Case:
    """The compiled robot and the logs' targets (the first SECONDS of each)."""
    robot = ps.compiled_robot(ctx)
    if any(j.find("mimic") is not None for j in ET.parse(robot.urdf).getroot().findall("joint")):
        raise RuntimeError(f"{robot.urdf.name} has mimic joints, which this benchmark does not drive")
    seconds = QUICK_SECONDS if ctx["quick"] else SECONDS
    logs = Path(ctx["assets"]) / "logs"
    return Case(robot, [ps.replay_targets(ctx, logs / f"{name}.jsonl", seconds) for name in LOGS])


def clamp(value: float, lower: float, upper: float) -> float:
    return min(max(value, lower), upper)


# ---------------------------------------------------------------- PyBullet


def pybullet_module():
    """Imports pybullet, keeping its build-time banner off stdout."""
    with ps.stdout_to_stderr():
        import pybullet
    return pybullet


@dataclass
class BulletRobot:
    """A robot loaded in a PyBullet DIRECT client and what driving it needs."""

    client: int
    body: int
    joint_index: list[int]  # per coordinate of the trajectory
    lower: list[float]
    upper: list[float]
    effort: list[float]
    velocity: list[float]
    link_name: dict[int, str]
    allowed: set[frozenset[str]]


def load_pybullet(p, robot: ps.Robot, joints: list[str], gravity: bool) -> BulletRobot:
    """PyBullet's URDF importer on the compiled robot, with egotwin's solver
    settings, default motors off, and self-collision restricted to egotwin's
    pairs. Settings: PyBullet Quickstart Guide (loadURDF flags,
    setPhysicsEngineParameter, setCollisionFilterPair, changeDynamics),
    https://docs.google.com/document/d/10sXEhzFRSnvFcl3XxNGhnD4N2SedqwdAvK3dsihxVUA"""
    client = p.connect(p.DIRECT)
    p.setPhysicsEngineParameter(fixedTimeStep=1.0 / PHYSICS_HZ, numSolverIterations=SOLVER_ITERATIONS,
                                solverResidualThreshold=SOLVER_RESIDUAL,
                                contactBreakingThreshold=CONTACT_BREAKING_THRESHOLD, physicsClientId=client)
    p.setGravity(0, 0, GRAVITY if gravity else 0, physicsClientId=client)
    # Inertia from the file (not recomputed from the shapes), cylinders as
    # cylinders (not hulls), self-collision on (filtered below).
    flags = p.URDF_USE_INERTIA_FROM_FILE | p.URDF_USE_IMPLICIT_CYLINDER | p.URDF_USE_SELF_COLLISION
    body = p.loadURDF(str(robot.urdf), useFixedBase=True, flags=flags, physicsClientId=client)
    by_name: dict[str, int] = {}
    link_name = {-1: p.getBodyInfo(body, physicsClientId=client)[0].decode()}
    lower, upper, effort, velocity = {}, {}, {}, {}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, j, physicsClientId=client)
        name = info[1].decode()
        by_name[name] = j
        link_name[j] = info[12].decode()
        lower[name], upper[name] = info[8], info[9]
        effort[name] = info[10] if info[10] > 0 else DEFAULT_EFFORT
        velocity[name] = info[11] if info[11] > 0 else DEFAULT_VELOCITY
        # egotwin's bodies have no damping; PyBullet's default is 0.04.
        p.changeDynamics(body, j, linearDamping=0, angularDamping=0, jointDamping=0, physicsClientId=client)
        # The default velocity motors off (force 0) until the PD takes over.
        p.setJointMotorControl2(body, j, p.VELOCITY_CONTROL, force=0, physicsClientId=client)
    missing = [j for j in joints if j not in by_name]
    if missing:
        raise RuntimeError(f"pybullet: joints not in the URDF: {missing[:4]}")
    allowed = {frozenset(pair) for pair in robot.self_contact_pairs}
    apply_pair_filter(p, client, body, link_name, allowed)
    return BulletRobot(client, body, [by_name[j] for j in joints], [lower[j] for j in joints],
                       [upper[j] for j in joints], [effort[j] for j in joints], [velocity[j] for j in joints],
                       link_name, allowed)


def apply_pair_filter(p, client: int, body: int, link_name: dict[int, str], allowed: set[frozenset[str]]) -> None:
    """Every pair of the robot's links with collision shapes: enabled where
    egotwin lets the pair collide, disabled otherwise."""
    shaped = [l for l in link_name if p.getCollisionShapeData(body, l, physicsClientId=client)]
    for i, a in enumerate(shaped):
        for b in shaped[i + 1:]:
            enable = frozenset((link_name[a], link_name[b])) in allowed
            p.setCollisionFilterPair(body, body, a, b, 1 if enable else 0, physicsClientId=client)


def reset_pybullet(p, br: BulletRobot, q: list[float]) -> None:
    """At rest at q."""
    for j, value in zip(br.joint_index, q):
        p.resetJointState(br.body, j, value, 0.0, physicsClientId=br.client)


def set_pd(p, br: BulletRobot, q_target: list[float]) -> None:
    """POSITION_CONTROL toward q_target with egotwin's gains, effort and rated
    speed (maxVelocity, which only setJointMotorControl2 takes)."""
    for k, j in enumerate(br.joint_index):
        p.setJointMotorControl2(br.body, j, p.POSITION_CONTROL, targetPosition=q_target[k], targetVelocity=0.0,
                                force=br.effort[k], positionGain=POSITION_GAIN, velocityGain=VELOCITY_GAIN,
                                maxVelocity=br.velocity[k], physicsClientId=br.client)


def compensate_gravity(p, br: BulletRobot, all_joints: list[int]) -> None:
    """Joint torques that cancel gravity at the current q (PyBullet's inverse
    dynamics at zero velocity and acceleration), applied for the next step."""
    states = p.getJointStates(br.body, all_joints, physicsClientId=br.client)
    q = [s[0] for s in states]
    zero = [0.0] * len(q)
    tau = p.calculateInverseDynamics(br.body, q, zero, zero, physicsClientId=br.client)
    p.setJointMotorControlArray(br.body, all_joints, p.TORQUE_CONTROL, forces=tau, physicsClientId=br.client)


def replay_pybullet(p, robot: ps.Robot, traj: ps.Trajectory, gravity_compensated: bool = False) -> dict:
    """One log through PyBullet: the stepping loop timed, contacts counted off the clock."""
    br = load_pybullet(p, robot, traj.joints, gravity=gravity_compensated)
    try:
        moving = [j for j in range(p.getNumJoints(br.body, physicsClientId=br.client))
                  if p.getJointInfo(br.body, j, physicsClientId=br.client)[2] != p.JOINT_FIXED]
        steps = int(round(PHYSICS_HZ / traj.rate_hz))
        first = [clamp(v, lo, hi) for v, lo, hi in zip(traj.target[0], br.lower, br.upper)]
        reset_pybullet(p, br, first)
        achieved, contacts, outside = [], 0, set()
        wall = 0.0
        for row in traj.target:
            start = time.perf_counter()
            set_pd(p, br, [clamp(v, lo, hi) for v, lo, hi in zip(row, br.lower, br.upper)])
            for _ in range(steps):
                if gravity_compensated:
                    compensate_gravity(p, br, moving)
                p.stepSimulation(physicsClientId=br.client)
            states = p.getJointStates(br.body, br.joint_index, physicsClientId=br.client)
            achieved.append([s[0] for s in states])
            wall += time.perf_counter() - start
            points = p.getContactPoints(br.body, br.body, physicsClientId=br.client)
            contacts += len(points)
            for c in points:
                pair = frozenset((br.link_name[c[3]], br.link_name[c[4]]))
                if pair not in br.allowed:
                    outside.add(pair)
    finally:
        p.disconnect(physicsClientId=br.client)
    return {"realtime_factor": traj.seconds / wall, "log_s": traj.seconds, "wall_s": wall,
            "tracking_error": ps.tracking(traj, achieved, robot.groups),
            "contacts_per_frame": contacts / len(traj.target),
            "contact_pairs_outside_filter": len(outside)}


def first_seconds(traj: ps.Trajectory, seconds: float) -> ps.Trajectory:
    """The first `seconds` of a trajectory."""
    keep = int(round(seconds * traj.rate_hz))
    return ps.Trajectory(traj.log, traj.rate_hz, traj.joints, traj.target[:keep], traj.achieved[:keep])


def run_pybullet(case: Case, quick: bool) -> dict:
    """PyBullet on every log, and (not with --quick) what gravity on plus
    compensation through its API costs, both ways on the first second of the
    first log."""
    p = pybullet_module()
    per_log = {t.log: replay_pybullet(p, case.robot, t) for t in case.trajectories}
    out = {"version": ps.version_of("pybullet"), "per_log": per_log,
           "realtime_factor": min(r["realtime_factor"] for r in per_log.values()),
           "gravity": "off (equivalent to egotwin's gravity + compensation on a fixed base)"}
    if not quick:
        t = first_seconds(case.trajectories[0], QUICK_SECONDS)
        plain = replay_pybullet(p, case.robot, t)
        compensated = replay_pybullet(p, case.robot, t, gravity_compensated=True)
        out["gravity_compensated"] = {"log": t.log, "log_s": t.seconds,
                                      "realtime_factor_gravity_off": plain["realtime_factor"],
                                      "realtime_factor_compensated": compensated["realtime_factor"],
                                      "tracking_rms_rad_gravity_off": plain["tracking_error"]["rms_rad"],
                                      "tracking_rms_rad_compensated": compensated["tracking_error"]["rms_rad"]}
    return out


# ---------------------------------------------------------------- MuJoCo


def mujoco_urdf_text(urdf: Path) -> str:
    """The URDF with MuJoCo's compiler options (MuJoCo XML reference,
    compiler: https://mujoco.readthedocs.io/en/stable/XMLreference.html#compiler):
    fixed-joint links kept as bodies (fusestatic false, so pairs are per link),
    visuals dropped, egotwin's smallest mass and inertia (bullet_world.cc)."""
    root = ET.parse(urdf).getroot()
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", fusestatic="false", discardvisual="true", strippath="false",
                  boundmass="1e-4", boundinertia="1e-9", balanceinertia="true")
    return ET.tostring(root, encoding="unicode")


@dataclass
class MujocoRobot:
    """A compiled MuJoCo model and what driving it needs."""

    model: object
    qadr: list[int]      # per trajectory coordinate: its qpos address
    act: list[int]       # per trajectory coordinate: its actuator
    lower: list[float]
    upper: list[float]
    excludes: int


def hand_bits(robot: ps.Robot) -> dict[str, int]:
    """Link name -> the collision bit of its hand (1 << 1, 1 << 2, ...): a
    geom collides with another of its own hand only."""
    out: dict[str, int] = {}
    for k, group in enumerate(sorted(robot.hand_links)):
        for link in robot.hand_links[group]:
            out[link] = 1 << (k + 1)
    return out


def build_mujoco(mujoco, robot: ps.Robot, joints: list[str], omega: float, integrator: str) -> MujocoRobot:
    """MuJoCo's URDF compiler on the compiled robot, then (MjSpec) 1 ms
    steps, gravity compensation, hand-only collision bits with <exclude>s for
    the pairs egotwin leaves out, and a position servo per joint."""
    spec = mujoco.MjSpec.from_string(mujoco_urdf_text(robot.urdf))
    spec.option.timestep = 1.0 / PHYSICS_HZ
    spec.option.integrator = {"euler": mujoco.mjtIntegrator.mjINT_EULER,
                              "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}[integrator]
    bits = hand_bits(robot)
    allowed = {frozenset(p) for p in robot.self_contact_pairs}
    for body in spec.bodies:
        # Body gravcomp: https://mujoco.readthedocs.io/en/stable/XMLreference.html#body-gravcomp
        body.gravcomp = 1.0
        bit = bits.get(body.name, 0)
        for geom in body.geoms:
            geom.contype = bit
            geom.conaffinity = bit
    # Pairs within a hand egotwin does not let collide (MuJoCo's own parent
    # filter already drops bodies welded together or to their parent's weld,
    # the same rule; excluding those again is harmless).
    excludes = 0
    for links in robot.hand_links.values():
        names = sorted(links)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                if frozenset((a, b)) not in allowed:
                    spec.add_exclude(bodyname1=a, bodyname2=b)
                    excludes += 1
    first = spec.compile()
    m0 = {mujoco.mj_id2name(first, mujoco.mjtObj.mjOBJ_JOINT, j): first.dof_M0[first.jnt_dofadr[j]]
          for j in range(first.njnt)}
    efforts = joint_limits(robot.urdf)
    for name in joints:
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        # Position actuator: https://mujoco.readthedocs.io/en/stable/XMLreference.html#actuator-position
        act.set_to_position(kp=m0[name] * omega ** 2, dampratio=MUJOCO_DAMPRATIO)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        effort = efforts[name][0] if efforts[name][0] > 0 else DEFAULT_EFFORT
        act.forcerange = [-effort, effort]
    model = spec.compile()
    jid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints]
    aid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in joints]
    return MujocoRobot(model, [int(model.jnt_qposadr[j]) for j in jid], aid,
                       [float(model.jnt_range[j][0]) for j in jid], [float(model.jnt_range[j][1]) for j in jid],
                       excludes)


def joint_limits(urdf: Path) -> dict[str, tuple[float, float]]:
    """Joint name -> (effort, velocity) from the URDF's <limit>s (0 where absent)."""
    out = {}
    for j in ET.parse(urdf).getroot().findall("joint"):
        limit = j.find("limit")
        effort = float(limit.get("effort", 0)) if limit is not None else 0.0
        velocity = float(limit.get("velocity", 0)) if limit is not None else 0.0
        out[j.get("name")] = (effort, velocity)
    return out


def replay_mujoco(mujoco, robot: ps.Robot, traj: ps.Trajectory, servo: tuple[float, str]) -> dict:
    """One log through MuJoCo with servo (natural frequency, integrator): the stepping loop timed."""
    mr = build_mujoco(mujoco, robot, traj.joints, *servo)
    model = mr.model
    data = mujoco.MjData(model)
    steps = int(round(PHYSICS_HZ / traj.rate_hz))
    first = [clamp(v, lo, hi) for v, lo, hi in zip(traj.target[0], mr.lower, mr.upper)]
    for a, q, v in zip(mr.qadr, mr.act, first):
        data.qpos[a] = v
        data.ctrl[q] = v
    mujoco.mj_forward(model, data)
    achieved, contacts, outside = [], 0, set()
    allowed = {frozenset(p) for p in robot.self_contact_pairs}
    body_name = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(model.nbody)]
    ctrl, qpos = data.ctrl, data.qpos
    wall = 0.0
    for row in traj.target:
        start = time.perf_counter()
        for k, v in enumerate(row):
            ctrl[mr.act[k]] = clamp(v, mr.lower[k], mr.upper[k])
        mujoco.mj_step(model, data, steps)
        achieved.append([float(qpos[a]) for a in mr.qadr])
        wall += time.perf_counter() - start
        contacts += data.ncon
        for c in data.contact[:data.ncon]:
            pair = frozenset((body_name[model.geom_bodyid[c.geom1]], body_name[model.geom_bodyid[c.geom2]]))
            if pair not in allowed:
                outside.add(pair)
    return {"realtime_factor": traj.seconds / wall, "log_s": traj.seconds, "wall_s": wall,
            "tracking_error": ps.tracking(traj, achieved, robot.groups),
            "contacts_per_frame": contacts / len(traj.target), "contact_pairs_outside_filter": len(outside),
            "excluded_body_pairs": mr.excludes}


def mujoco_variant(mujoco, case: Case, servo: tuple[float, str]) -> dict:
    """MuJoCo on every log with one servo setting."""
    per_log = {t.log: replay_mujoco(mujoco, case.robot, t, servo) for t in case.trajectories}
    return {"per_log": per_log, "realtime_factor": min(r["realtime_factor"] for r in per_log.values()),
            "servo_omega_rad_s": servo[0], "integrator": servo[1]}


def run_mujoco(case: Case) -> dict:
    """MuJoCo on every log: the headline servo and the default integrator's."""
    import mujoco

    out = {"version": mujoco.__version__, "gravity": "on, body gravcomp 1", "solver": "default (Newton)"}
    out.update(mujoco_variant(mujoco, case, MUJOCO_HEADLINE))
    out["default_integrator"] = mujoco_variant(mujoco, case, MUJOCO_DEFAULT_INTEGRATOR)
    return out


# ---------------------------------------------------------------- ours


def run_ours(ctx: dict, case: Case) -> dict:
    """egotwin-bench replay --json: its default on every log, and its other
    OURS_VARIANTS on the logs it runs them on."""
    bench = ps.bench_json(ctx, "replay")
    variants: dict[str, dict] = {v: {} for v in OURS_VARIANTS}
    for log in LOGS:
        if log not in bench:
            continue
        for variant in OURS_VARIANTS:
            if variant not in bench[log]:
                continue
            figures = dict(bench[log][variant])
            figures["tracking_error"] = dict(figures["tracking_error"])
            figures["tracking_error"]["rms_rad"] = ps.combined_rms(figures["tracking_error"], case.robot.groups)
            variants[variant][log] = figures
    if not variants["default"]:
        raise RuntimeError("egotwin-bench replay --json has none of the logs " + ", ".join(LOGS))
    out: dict = {"per_log": variants["default"], "source": "egotwin-bench replay --json (<log>.default)",
                 "realtime_factor": min(r["realtime_factor"] for r in variants["default"].values())}
    for variant in OURS_VARIANTS[1:]:
        if variants[variant]:
            out[variant] = {"per_log": variants[variant],
                            "realtime_factor": min(r["realtime_factor"] for r in variants[variant].values())}
    return out


def ratios(ours: dict, peer: dict) -> dict:
    """ours / peer realtime factor per log; of the aggregates (the minimum
    over the logs both have: each engine's slowest log, which need not be
    the same log); and over the per-log ratios, the worst and the geometric mean."""
    common = [log for log in peer["per_log"] if log in ours["per_log"]]
    out = {log: ps.ratio(ours["per_log"][log]["realtime_factor"], peer["per_log"][log]["realtime_factor"])
           for log in common}
    per_log = [r for r in out.values() if r is not None]
    if common:
        out["realtime_factor"] = ps.ratio(min(ours["per_log"][log]["realtime_factor"] for log in common),
                                          min(peer["per_log"][log]["realtime_factor"] for log in common))
    if per_log:
        out["worst_log"] = min(per_log)
        out["geomean_over_logs"] = math.exp(sum(math.log(r) for r in per_log) / len(per_log))
    return out


def best_of(runs: list[dict]) -> dict:
    """Repeated passes of one engine merged: per log the pass with the highest
    realtime factor (its figures, and every pass's realtime factor in
    `realtime_factor_runs`), the aggregate recomputed; nested variants alike."""
    out = dict(runs[-1])
    per_log = {}
    for log in runs[0]["per_log"]:
        entries = [r["per_log"][log] for r in runs if log in r.get("per_log", {})]
        best = max(entries, key=lambda e: e["realtime_factor"])
        per_log[log] = dict(best, realtime_factor_runs=[e["realtime_factor"] for e in entries])
    out["per_log"] = per_log
    out["realtime_factor"] = min(e["realtime_factor"] for e in per_log.values())
    out["repeats"] = len(runs)
    for key, value in runs[0].items():
        if isinstance(value, dict) and "per_log" in value:
            out[key] = best_of([r[key] for r in runs if key in r])
    return out


def attempt(fn) -> dict:
    """fn(), or its error as a string: one engine's failure is a figure, not the run's end."""
    try:
        return fn()
    except Exception as e:
        return {"error": f"{type(e).__name__}: {e}"}


def run(ctx: dict) -> dict:
    """Every physics peer and ours. The machine is shared, so MuJoCo and ours
    (each well under a minute a pass) run REPEATS passes, alternating, and
    keep each log's best; PyBullet (over a minute a pass, far behind) one."""
    case = load_case(ctx)
    repeats = 1 if ctx["quick"] else REPEATS
    out: dict = {"robot": ps.ROBOT, "logs": list(LOGS), "seconds_per_log": case.trajectories[0].seconds,
                 "physics_hz": PHYSICS_HZ, "repeats": {"ours": repeats, "mujoco": repeats, "pybullet": 1},
                 "aggregate": "realtime_factor = the minimum over the logs of each log's best pass"}
    out["pybullet"] = attempt(lambda: run_pybullet(case, ctx["quick"]))
    passes: dict[str, list[dict]] = {"mujoco": [], "ours": []}
    for _ in range(repeats):
        passes["mujoco"].append(attempt(lambda: run_mujoco(case)))
        passes["ours"].append(attempt(lambda: run_ours(ctx, case)))
    for name, runs in passes.items():
        good = [r for r in runs if "error" not in r]
        out[name] = best_of(good) if good else runs[-1]
    if ctx["quick"]:
        out["note"] = (f"quick: the peers replay the first {QUICK_SECONDS:g} s of each log, egotwin-bench replay "
                       f"always {SECONDS:g} s: the ratios are indicative only")
    if "error" not in out["ours"]:
        out["ratios"] = {peer: ratios(out["ours"], out[peer]) for peer in ("pybullet", "mujoco")
                         if "error" not in out[peer]}
        if "mujoco" in out["ratios"]:
            out["ratios"]["mujoco"]["default_integrator"] = ratios(out["ours"], out["mujoco"]["default_integrator"])
        if "pybullet" in out["ratios"] and "motor_rows" in out["ours"]:
            out["ratios"]["pybullet"]["ours_motor_rows"] = ratios(out["ours"]["motor_rows"], out["pybullet"])
    return out


if __name__ == "__main__":
    ps.standalone(run, __doc__)
