"""Retargeting peers: dex-retargeting's vector and DexPilot optimizers beside
egotwin's fingertip retargeter and HaMeR map, on one keypoint stream and the
DG-5F right hand, in one run.

What is measured:

- the stream: egotwin-bench retarget's fingertip stream, 10 s of a 100 Hz
  right hand whose 20 anatomical angles vary sinusoidally
  (tests/bench/retarget_bench.cc), as 21 keypoints in the wrist frame W.
  egotwin has no hook yet that writes those keypoints, so they are made
  here by human_keypoints(), a test-harness transcription of egotwin's
  human hand model (docs/human-hand.md; checked against the figures that
  page gives and against `egotwin synth-log --keypoints`);
- the targets, as egotwin's fingertip retargeter sets them
  (retarget/fingertip_retarget.h): t_k = s R_PalmWrist (p_tip_k - p_wrist)
  in the palm frame, R_PalmWrist and s from the robot's open hand and the
  standard human hand. Both peers get these vectors and this scale
  (`scaling_factor` = s rather than 1.0: the tip error is measured against
  these targets, so a peer aiming elsewhere would be judged on the wrong
  problem), expressed in the URDF root frame the peers work in;
- dex-retargeting 0.5.0, configured in code on the vendor DG-5F URDF
  (the palm and fingertip links egotwin's robot config names): `vector`
  (palm -> each fingertip) and `dexpilot` (its own wrist/fingertip
  vectors and pinch projection), low-pass filter off (egotwin's
  retargeter has none), other settings its defaults
  (dex_retargeting/retargeting_config.py). Sequential, warm-started as
  in teleoperation; a first pass untimed, then the timed pass:
  `us` = median wall time of SeqRetargeting.retarget() per frame;
- tip_error_mm: per frame the RMS over the five tips of |t_k - p_k(q)|,
  p_k from Pinocchio's FK of the solved q in the palm frame (what egotwin's
  FingertipResult::residual is); median (and p95) over frames;
- collision_frames: the share of frames with a pair in contact by egotwin's
  collision audit. Until egotwin audits given joint poses, the poses go
  through `egotwin audit` as a log of right-glove samples read by a hand
  map that passes each value through (the degrees of each joint:
  identity_dg5f.yaml written in scratch), on the embedded models and, in
  full runs, on the vendor meshes (`_vendor`);
- retarget.ours: `egotwin-bench retarget --json` in the same run (the
  fingertip retargeter on the same stream, egotwin's C++ stream), and the
  HaMeR map on this module's keypoints (`egotwin import --from npy
  --frame wrist`, then `egotwin replay --no-physics` for its joint targets
  and `egotwin audit` for its collision frames).
"""

from __future__ import annotations

import csv
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import peer_support as ps  # noqa: E402

RATE_HZ = 100.0
FRAMES = 1000            # retarget_bench.cc: 10 s at 100 Hz
QUICK_FRAMES = 200
PALM = "rl_dg_palm"      # assets/robots/r1pro_tesollo.yaml, hands.right
TIPS = ("rl_dg_1_tip", "rl_dg_2_tip", "rl_dg_3_tip", "rl_dg_4_tip", "rl_dg_5_tip")
TIP_KEYPOINTS = (4, 8, 12, 16, 20)
HUMAN_HAND_LENGTH = 0.19  # m, FingertipOptions::human_hand_length
HAND_JOINT = "rj_dg_{}_{}"

# ---------------------------------------------------------------------------
# Test harness only: egotwin's human hand model (twin/human_hand.h), written
# from the tables of docs/human-hand.md (Buchholz, Armstrong & Goldstein
# 1992), to make the keypoint stream egotwin-bench retarget uses. Replace it
# with egotwin's own keypoints once egotwin writes them (see HOOKS).
# ---------------------------------------------------------------------------
THUMB_SEGMENTS = (0.118, 0.251, 0.196, 0.158)       # wrist-CMC, metacarpal, proximal, distal
FINGER_SEGMENTS = ((0.463, 0.245, 0.143, 0.097),    # index: wrist-MCP, proximal, middle, distal
                   (0.446, 0.266, 0.170, 0.108),    # middle
                   (0.421, 0.244, 0.165, 0.107),    # ring
                   (0.414, 0.204, 0.117, 0.093))    # little
THUMB_CMC_AXIAL = 0.073
FINGER_MCP_AXIAL = (0.447, 0.446, 0.409, 0.368)
FINGER_MCP_SIDE = (1.0, 0.0, -1.0, -1.0)
FINGER_REST_DEG = (5.0, 0.0, -5.0, -10.0)
THUMB_REST_DEG = 45.0
THUMB_ROLL_DEG = -45.0
DOC_FLAT_HAND_MM = {9: (84.7, 0.0), 12: (188.1, 0.0), 5: (84.9, 22.9), 17: (69.9, -36.0), 1: (13.9, 17.6),
                    4: (95.2, 98.9)}  # docs/human-hand.md, "Bone lengths": the default flat hand

HOOKS = {
    "keypoints": "egotwin-bench retarget --write-keypoints FILE.npy (the stream it retargets, (N, 21, 3) in W)",
    "fingertip": ("egotwin retarget-keypoints KEYPOINTS.npy --robot r1pro_tesollo --side right --method "
                  "fingertip|hamer --out q.csv (per frame: the hand's q, residual, iterations, microseconds)"),
    "audit_poses": ("egotwin audit --poses q.csv (joint-name columns, one row per frame) instead of a log and a "
                    "hand map; meanwhile the identity hand map below stands in"),
}


def _rot(axis: int, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def human_keypoints(angles: np.ndarray, right: bool = True, length: float = HUMAN_HAND_LENGTH) -> np.ndarray:
    """The 21 keypoints (m, wrist frame W) of the standard human hand at 20
    anatomical angles (rad, Manus slot order). Test harness only (above)."""
    x = np.array([1.0, 0.0, 0.0])
    p = np.zeros((21, 3))
    cmc = math.acos(THUMB_CMC_AXIAL / THUMB_SEGMENTS[0])
    p[1] = THUMB_SEGMENTS[0] * length * np.array([math.cos(cmc), math.sin(cmc), 0.0])
    r = (_rot(2, math.radians(THUMB_REST_DEG)) @ _rot(2, -angles[1]) @ _rot(1, angles[0])
         @ _rot(0, math.radians(THUMB_ROLL_DEG)))
    p[2] = p[1] + THUMB_SEGMENTS[1] * length * (r @ x)
    r = r @ _rot(1, angles[2])
    p[3] = p[2] + THUMB_SEGMENTS[2] * length * (r @ x)
    r = r @ _rot(1, angles[3])
    p[4] = p[3] + THUMB_SEGMENTS[3] * length * (r @ x)
    for f in range(4):
        seg = FINGER_SEGMENTS[f]
        a = FINGER_MCP_SIDE[f] * math.acos(min(1.0, FINGER_MCP_AXIAL[f] / seg[0]))
        k = 5 + 4 * f
        p[k] = seg[0] * length * np.array([math.cos(a), math.sin(a), 0.0])
        r = _rot(2, math.radians(FINGER_REST_DEG[f])) @ _rot(2, angles[4 + 4 * f]) @ _rot(1, angles[5 + 4 * f])
        p[k + 1] = p[k] + seg[1] * length * (r @ x)
        r = r @ _rot(1, angles[6 + 4 * f])
        p[k + 2] = p[k + 1] + seg[2] * length * (r @ x)
        r = r @ _rot(1, angles[7 + 4 * f])
        p[k + 3] = p[k + 2] + seg[3] * length * (r @ x)
    if not right:
        p[:, 1] = -p[:, 1]
    return p


def bench_angles(frames: int) -> np.ndarray:
    """retarget_bench.cc's sinusoidal hand: (frames, 20) anatomical angles (rad)."""
    out = np.zeros((frames, 20))
    for n in range(frames):
        for i in range(20):
            spread = i % 4 == 0
            mid = (0.3 if i == 0 else 0.0) if spread else 0.6
            amp = 0.2 if spread else 0.6
            out[n, i] = mid + amp * math.sin(2 * math.pi * (0.3 + 0.025 * i) * n * 0.01 + 0.7 * i)
    return out


def wrist_frame(points: np.ndarray, right: bool) -> tuple[np.ndarray, np.ndarray]:
    """W rebuilt from keypoints 0, 5, 9, 17 (docs/human-hand.md): origin and
    rotation (columns: W's axes in the points' frame)."""
    o = points[0]
    x = points[9] - o
    x /= np.linalg.norm(x)
    n = np.cross(points[5] - o, points[17] - o)
    z = -n if right else n
    z = z - x * (z @ x)
    z /= np.linalg.norm(z)
    return o, np.column_stack([x, np.cross(z, x), z])


def check_human_model(ctx: dict) -> dict:
    """How far human_keypoints() is from egotwin's model: against the flat
    hand of docs/human-hand.md (0.1 mm figures) and against the keypoints of
    `egotwin synth-log --keypoints` driven by the glove values of that log
    (nearest sample in time; the log adds position and glove noise)."""
    flat = human_keypoints(np.zeros(20))
    doc_err = max(math.hypot(flat[k, 0] * 1e3 - x, flat[k, 1] * 1e3 - y) for k, (x, y) in DOC_FLAT_HAND_MM.items())
    log = Path(ctx["scratch"]) / "synth_hand_exercise_keypoints.jsonl"
    ps.run_tool([str(ctx["egotwin"]), "synth-log", "--scenario", "hand-exercise", "--keypoints", "--duration", "4",
                 "--out", str(log)], ps.egotwin_env(ctx))
    glove, keypoints = [], []
    for line in log.read_text().splitlines():
        rec = json.loads(line)
        if rec.get("side") != "right":
            continue
        if rec["type"] == "glove":
            glove.append((rec["t"], np.radians(rec["values"])))
        elif rec["type"] == "keypoints":
            keypoints.append((rec["t"], np.asarray(rec["points"], float)))
    errors = []
    times = np.array([t for t, _ in glove])
    for t, pts in keypoints:
        g = glove[int(np.argmin(np.abs(times - t)))]
        if abs(g[0] - t) > 0.002:
            continue
        o, rot = wrist_frame(pts, True)
        local = (pts - o) @ rot
        errors.append(float(np.sqrt(np.mean(np.sum((local - human_keypoints(g[1])) ** 2, axis=1)))))
    errors.sort()
    return {"flat_hand_vs_doc_max_mm": doc_err,
            "synth_log_rms_mm_median": errors[len(errors) // 2] * 1e3 if errors else None,
            "synth_log_frames": len(errors)}


# ---------------------------------------------------------------------------
# The robot hand: Pinocchio FK of the vendor DG-5F (the measuring stick)
# ---------------------------------------------------------------------------

class Hand:
    """The right DG-5F: its joints, limits, and fingertips in the palm frame."""

    def __init__(self, urdf: Path):
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(urdf))
        self.data = self.model.createData()
        self.joints = [self.model.names[j] for j in range(1, self.model.njoints)]
        self.palm = self.model.getFrameId(PALM)
        self.tips = [self.model.getFrameId(t) for t in TIPS]
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()

    def q_of(self, names: list[str], values) -> np.ndarray:
        """A Pinocchio configuration from named joint values."""
        q = self.pin.neutral(self.model)
        for name, v in zip(names, values):
            if self.model.existJointName(name):
                q[self.model.joints[self.model.getJointId(name)].idx_q] = v
        return q

    def tips_in_palm(self, q: np.ndarray) -> np.ndarray:
        """(5, 3): the fingertip origins in the palm frame (m)."""
        self.pin.framesForwardKinematics(self.model, self.data, q)
        palm = self.data.oMf[self.palm]
        return np.array([palm.rotation.T @ (self.data.oMf[t].translation - palm.translation) for t in self.tips])

    def root_from_palm(self) -> np.ndarray:
        """The palm frame's rotation in the URDF root frame (fixed joints only)."""
        q = self.pin.neutral(self.model)
        self.pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.palm].rotation.copy()

    def open_q(self) -> np.ndarray:
        """Every hand joint 0, clamped into its limits."""
        return np.clip(self.pin.neutral(self.model), self.lower, self.upper)


def targets_setup(hand: Hand) -> tuple[np.ndarray, float]:
    """R_PalmWrist and s as egotwin's fingertip retargeter fixes them
    (retarget/fingertip_retarget.h), from the open robot hand."""
    p = hand.tips_in_palm(hand.open_q())
    n = np.cross(p[1], p[4])
    n /= np.linalg.norm(n)
    x = p[2] - n * (n @ p[2])
    x /= np.linalg.norm(x)
    y = np.cross(n, x)
    if y @ p[0] < 0:  # the thumb on +y for a right hand
        y = -y
    rot = np.column_stack([x, y, np.cross(x, y)])
    human = human_keypoints(np.zeros(20))
    scale = sum(np.linalg.norm(p[k]) for k in range(1, 5)) / sum(
        np.linalg.norm(human[TIP_KEYPOINTS[k]] - human[0]) for k in range(1, 5))
    return rot, float(scale)


def tip_targets(keypoints: np.ndarray, rot: np.ndarray, scale: float) -> np.ndarray:
    """(5, 3) t_k = s R_PalmWrist (p_tip_k - p_wrist)."""
    return scale * (keypoints[list(TIP_KEYPOINTS)] - keypoints[0]) @ rot.T


def tip_error(hand: Hand, q: np.ndarray, targets: np.ndarray) -> float:
    """m: RMS over the five tips of |t_k - p_k(q)| (FingertipResult::residual)."""
    d = hand.tips_in_palm(q) - targets
    return float(np.sqrt(np.mean(np.sum(d * d, axis=1))))


# ---------------------------------------------------------------------------
# dex-retargeting
# ---------------------------------------------------------------------------

def dex_config(kind: str, urdf: Path, scale: float) -> dict:
    """The RetargetingConfig fields (dex_retargeting/retargeting_config.py)."""
    cfg = {"type": kind, "urdf_path": str(urdf), "scaling_factor": scale,
           "low_pass_alpha": -1.0}  # outside [0, 1]: no filter (retargeting_config.py build())
    if kind == "vector":
        cfg.update(target_origin_link_names=[PALM] * 5, target_task_link_names=list(TIPS),
                   target_link_human_indices=[[0] * 5, list(TIP_KEYPOINTS)])
    else:
        cfg.update(wrist_link_name=PALM, finger_tip_link_names=list(TIPS))
    return cfg


def build_dex(kind: str, urdf: Path, scale: float):
    from dex_retargeting.retargeting_config import RetargetingConfig

    with ps.stdout_to_stderr():
        return RetargetingConfig.from_dict(dex_config(kind, urdf, scale)).build()


def dex_stream(retargeting, keypoints: np.ndarray, root_rot: np.ndarray, wrist_rot: np.ndarray) -> tuple[list, list]:
    """Solves every frame in order; returns the solutions (robot dof order)
    and the microseconds per frame. The reference vectors: the peer's own
    human indices, rotated into the palm frame as egotwin's targets are
    (R_PalmWrist) and on into the URDF root frame."""
    idx = retargeting.optimizer.target_link_human_indices
    origin, task = idx[0], idx[1]
    rot = root_rot @ wrist_rot
    qs, us = [], []
    with ps.stdout_to_stderr():
        for k in keypoints:
            ref = (k[task] - k[origin]) @ rot.T
            start = time.perf_counter()
            q = retargeting.retarget(ref)
            us.append((time.perf_counter() - start) * 1e6)
            qs.append(q)
    return qs, us


def quantiles(values: list[float]) -> dict:
    v = sorted(values)
    pick = lambda p: v[min(len(v) - 1, int(p * len(v)))]  # noqa: E731
    return {"median": pick(0.5), "p95": pick(0.95), "mean": sum(v) / len(v)}


# ---------------------------------------------------------------------------
# egotwin's audit on given poses, and the HaMeR map on these keypoints
# ---------------------------------------------------------------------------

def identity_map(path: Path) -> Path:
    """A hand map whose outputs are its inputs: glove value i (deg) ->
    joint i of the right DG-5F (rj_dg_1_1 .. rj_dg_5_4), clamped to the
    limits (docs/hand-maps.md, the schema)."""
    lines = ["name: identity_dg5f", "description: each input passed through to one joint (peer poses)",
             f"robot: {ps.ROBOT}", "input: manus", "units: deg", "joints:", '  left: "lj_dg_{}"',
             '  right: "rj_dg_{}"', "outputs:"]
    for i in range(20):
        lines.append(f"  - {{joint: {i // 4 + 1}_{i % 4 + 1}, terms: [{{input: {i}}}]}}")
    path.write_text("\n".join(lines) + "\n")
    return path


def joint_columns() -> list[str]:
    return [HAND_JOINT.format(f, j) for f in range(1, 6) for j in range(1, 5)]


def audit_poses(ctx: dict, name: str, names: list[str], qs: list[np.ndarray]) -> dict:
    """Frames in collision by `egotwin audit` for right-hand poses, through
    a log of glove samples (degrees of each joint) and identity_map()."""
    scratch = Path(ctx["scratch"])
    order = {n: i for i, n in enumerate(names)}
    log = scratch / f"poses_{name}.jsonl"
    lines = [json.dumps({"type": "meta", "robot": ps.ROBOT, "hand": "dg5f", "source": "peer poses"})]
    for f, q in enumerate(qs):
        values = [math.degrees(float(q[order[j]])) for j in joint_columns()]
        lines.append(json.dumps({"type": "glove", "side": "right", "t": round(f / RATE_HZ, 6), "values": values}))
    log.write_text("\n".join(lines) + "\n")
    mapping = identity_map(scratch / "identity_dg5f.yaml")
    return audit_both(ctx, log, str(mapping), "identity_dg5f", f"audit_{name}")


def audit_both(ctx: dict, log: Path, mapping: str, mapping_name: str, out_name: str) -> dict:
    """audit_log() on the embedded models, and (full runs) on the vendor meshes."""
    out = audit_log(ctx, log, mapping, mapping_name, out_name, "embedded")
    if not ctx["quick"]:
        vendor = audit_log(ctx, log, mapping, mapping_name, out_name + "_vendor", "vendor")
        out.update({f"{k}_vendor": v for k, v in vendor.items() if k != "frames"})
    return out


def audit_log(ctx: dict, log: Path, mapping: str, mapping_name: str, out_name: str, source: str) -> dict:
    """`egotwin audit LOG --mapping M --hands right`: the share of frames
    with a right-hand pair in contact (and with any audited pair), and the
    pairs most often in contact."""
    out = Path(ctx["scratch"]) / out_name
    args = [str(ctx["egotwin"]), "audit", str(log), "--robot", ps.ROBOT, "--mapping", mapping, "--hands", "right",
            "--out", str(out)]
    env = ps.egotwin_env(ctx)
    if source == "vendor":  # the vendor meshes; the decomposition cache collision_peers also uses
        args += ["--model-source", "vendor"]
        env["EGOTWIN_MODEL_PATH"] = str(ctx["vendor"])
        env["EGOTWIN_CACHE_DIR"] = str(Path(ctx["scratch"]) / "decomposition_cache")
    ps.run_tool(args, env)
    frames = any_contact = hand_contact = 0
    counts: dict[str, int] = {}
    with open(out / "frames.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["mapping"] != mapping_name:
                continue
            frames += 1
            pairs = [p.split("/") for p in row["pairs"].split(";") if p]
            any_contact += bool(pairs)
            hand_contact += any(a.startswith("rl_") and b.startswith("rl_") for a, b in pairs)
            for a, b in pairs:
                counts[f"{a}/{b}"] = counts.get(f"{a}/{b}", 0) + 1
    top = sorted(counts.items(), key=lambda kv: -kv[1])[:5]
    return {"collision_frames": hand_contact / frames if frames else None,
            "collision_frames_any_pair": any_contact / frames if frames else None, "frames": frames,
            "top_pairs": {k: v / frames for k, v in top}}


def hamer_on_keypoints(ctx: dict, keypoints: np.ndarray, hand: Hand, targets: list[np.ndarray]) -> dict:
    """egotwin's HaMeR map (keypoints -> angles -> hamer_dg5f_egopi) on the
    same keypoints: imported as a wrist-frame npy, replayed for its joint
    targets (tip error as above) and audited (collision frames)."""
    scratch = Path(ctx["scratch"])
    npy = scratch / "peer_keypoints_R.npy"
    np.save(npy, keypoints.astype(np.float64))
    log = scratch / "peer_keypoints.jsonl"
    env = ps.egotwin_env(ctx)
    ps.run_tool([str(ctx["egotwin"]), "import", str(npy), "--from", "npy", "--fps", str(int(RATE_HZ)), "--side",
                 "right", "--frame", "wrist", "--out", str(log)], env)
    out = scratch / "replay_peer_keypoints"
    ps.run_tool([str(ctx["egotwin"]), "replay", str(log), "--robot", ps.ROBOT, "--mapping", "hamer_dg5f_egopi",
                 "--hands", "right", "--no-physics", "--out", str(out)], env)
    names, rows = read_targets(out / "trajectory.csv")
    errors = [tip_error(hand, hand.q_of(names, row), t) for row, t in zip(rows, targets)]
    result = {"tip_error_mm": {k: v * 1e3 for k, v in quantiles(errors).items()}, "frames": len(errors)}
    result["tip_error_note"] = "against the fingertip targets, which a joint-angle map does not aim at"
    result.update(audit_both(ctx, log, "hamer_dg5f_egopi", "hamer_dg5f_egopi", "audit_hamer"))
    return result


def read_targets(path: Path) -> tuple[list[str], list[list[float]]]:
    """trajectory.csv: the coordinate names and per frame their targets."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = [i for i, h in enumerate(header) if h.endswith(".target")]
        names = [header[i][: -len(".target")] for i in cols]
        return names, [[float(r[i]) for i in cols] for r in rows]


# ---------------------------------------------------------------------------

def egotwin_package(ctx: dict):
    """egotwin's Python package from the bench's build folder (BUILD/replay/python), or None."""
    package_dir = Path(ctx["bench"]).resolve().parent / "replay" / "python"
    if (package_dir / "egotwin").is_dir() and str(package_dir) not in sys.path:
        sys.path.insert(0, str(package_dir))
    os.environ.setdefault("EGOTWIN_ASSETS", str(ctx["assets"]))
    try:
        import egotwin
        return egotwin
    except ImportError:
        return None


def ours_figures(ctx: dict, keypoints: np.ndarray, hand: Hand, targets: list[np.ndarray]) -> dict:
    """egotwin's fingertip retargeter (egotwin-bench retarget's timing; its
    poses on this stream through the Python package, audited as dex's are)
    and its HaMeR map."""
    bench = ps.bench_json(ctx, "retarget")
    hamer = hamer_on_keypoints(ctx, keypoints, hand, targets)
    hamer["us_keypoints_to_input"] = bench.get("keypoints_to_hamer_input_us")
    out = {"us": bench.get("fingertip_retarget_us"), "us_cold": bench.get("fingertip_retarget_cold_us"),
           "tip_error_mm": bench.get("fingertip_retarget_residual_mm"),
           "iterations": bench.get("fingertip_retarget_iterations"),
           "stream": "egotwin-bench retarget's own (the same formula; 1000 frames)",
           "hamer_map": hamer}
    egotwin = egotwin_package(ctx)
    if egotwin is None:
        out["collision_frames"] = None
        out["collision_frames_note"] = "the egotwin package is not in the build folder (EGOTWIN_PYTHON_MODULE)"
        return out
    robot = egotwin.Robot(ps.ROBOT)
    result = egotwin.FingertipRetargeter(robot, "right").retarget(keypoints)
    out.update(audit_poses(ctx, "ours_fingertip", list(robot.coordinate_names), list(result.q)))
    out["collision_poses"] = "egotwin.FingertipRetargeter on this stream, warm-started frame to frame"
    return out


def dex_figures(ctx: dict, kind: str, urdf: Path, hand: Hand, keypoints: np.ndarray, targets: list[np.ndarray],
                wrist_rot: np.ndarray, scale: float) -> dict:
    """One dex-retargeting optimizer over the stream: time, tip error, collision frames."""
    retargeting = build_dex(kind, urdf, scale)
    names = list(retargeting.joint_names)
    root_rot = hand.root_from_palm()
    dex_stream(retargeting, keypoints, root_rot, wrist_rot)  # the untimed first pass
    qs, us = dex_stream(retargeting, keypoints, root_rot, wrist_rot)
    errors = [tip_error(hand, hand.q_of(names, q), t) for q, t in zip(qs, targets)]
    fig = {"us": quantiles(us)["median"], "us_p95": quantiles(us)["p95"],
           "tip_error_mm": quantiles(errors)["median"] * 1e3, "tip_error_mm_p95": quantiles(errors)["p95"] * 1e3}
    fig.update(audit_poses(ctx, f"dex_{kind}", names, qs))
    return fig


def run(ctx: dict) -> dict:
    """The retargeting figures (module docstring): egotwin-bench peers puts them under "retarget"."""
    if not ctx.get("vendor"):
        return {"skipped": "no vendor models (the peers are configured on the vendor DG-5F URDF)"}
    urdf = Path(ctx["vendor"]) / "tesollo_dg5f" / "dg5f_right.urdf"
    frames = QUICK_FRAMES if ctx["quick"] else FRAMES
    hand = Hand(urdf)
    wrist_rot, scale = targets_setup(hand)
    keypoints = np.array([human_keypoints(a) for a in bench_angles(frames)])
    egotwin = egotwin_package(ctx)
    if egotwin is not None:  # egotwin's own hand model, checked against the copy above
        own = egotwin.human_hand_keypoints(bench_angles(frames), "right")
        keypoints_check = float(np.abs(own - keypoints).max())
        keypoints = own
    targets = [tip_targets(k, wrist_rot, scale) for k in keypoints]
    out: dict = {"frames": frames, "scale": scale, "hooks_wanted": HOOKS,
                 "human_model_check": check_human_model(ctx),
                 "keypoints": ("egotwin.human_hand_keypoints (max |copy - egotwin| %.2g m)" % keypoints_check
                               if egotwin is not None else "the harness's copy of the hand model"),
                 "ours": ours_figures(ctx, keypoints, hand, targets)}
    dex: dict = {"version": ps.version_of("dex-retargeting")}
    for kind in ("vector", "dexpilot"):
        dex[kind] = dex_figures(ctx, kind, urdf, hand, keypoints, targets, wrist_rot, scale)
    # The headline figures: the vector optimizer, the closer of its two to the fingertip targets here.
    dex["headline"] = "vector"
    for key in ("us", "tip_error_mm", "collision_frames"):
        dex[key] = dex["vector"][key]
    out["dex_retargeting"] = dex
    out["ratios"] = {"note": "ours / peer: us (< 1: ours faster), tip_error_mm (< 1: ours closer)"}
    for kind in ("vector", "dexpilot"):
        out["ratios"][f"dex_{kind}_us"] = ps.ratio(out["ours"]["us"], dex[kind]["us"])
        out["ratios"][f"dex_{kind}_tip_error_mm"] = ps.ratio(out["ours"]["tip_error_mm"], dex[kind]["tip_error_mm"])
    return out


if __name__ == "__main__":
    ps.standalone(run, __doc__)
