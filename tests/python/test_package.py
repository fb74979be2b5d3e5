"""The egotwin package against the CLI (the same core, reached another way) and
against independent references: finite differences for Jacobians, FK round trips,
shapes, dtypes and errors a user meets.

Run by ctest (PythonPackage) in the venv scripts/python-envs.sh makes;
EGOTWIN_EXE names the CLI.
"""
import json
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import egotwin

EXE = os.environ.get("EGOTWIN_EXE", "egotwin")
ASSETS = Path(os.environ["EGOTWIN_ASSETS"]) if "EGOTWIN_ASSETS" in os.environ else None
LOGS = ASSETS / "logs" if ASSETS else None


def cli(*args: str) -> str:
    return subprocess.run([EXE, *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def robot():
    return egotwin.Robot("r1pro_tesollo")


def random_q(robot, rng):
    lo, hi = robot.q_lower.copy(), robot.q_upper.copy()
    lo[~np.isfinite(lo)], hi[~np.isfinite(hi)] = -np.pi, np.pi
    return robot.apply_mimic(rng.uniform(lo, hi))


def quat_to_matrix(x, y, z, w):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def test_robot_loads_with_names_and_limits(robot):
    assert robot.nq == len(robot.coordinate_names) == robot.q_lower.shape[0]
    assert robot.link_names[0] and len(robot.link_names) > robot.nq
    assert {"ego", "left_wrist", "right_wrist"} <= set(robot.camera_names)
    assert np.all(robot.q_lower <= robot.q_upper)
    assert "right_arm" in robot.groups


def test_fk_equals_the_cli_to_1e_12(robot):
    q = random_q(robot, np.random.default_rng(1))
    out = json.loads(cli("fk", "--robot", "r1pro_tesollo", "--q", ",".join(repr(float(v)) for v in q)))
    X = robot.link_poses(q)[0]
    assert X.shape == (len(robot.link_names), 4, 4)
    worst = 0.0
    for i, name in enumerate(robot.link_names):
        pose = out["links"][name]
        worst = max(worst, np.abs(X[i, :3, 3] - pose["p"]).max(),
                    np.abs(X[i, :3, :3] - quat_to_matrix(*pose["quat_xyzw"])).max())
    assert worst < 1e-12
    F = robot.frame_poses(q)[0]
    for i, name in enumerate(robot.frame_names):
        assert np.abs(F[i, :3, 3] - out["frames"][name]["p"]).max() < 1e-12


def test_batched_fk_is_each_row_alone(robot):
    rng = np.random.default_rng(2)
    qs = np.stack([random_q(robot, rng) for _ in range(5)])
    batch = robot.link_poses(qs)
    for i in range(5):
        np.testing.assert_array_equal(batch[i], robot.link_poses(qs[i])[0])


def test_link_jacobian_matches_finite_differences(robot):
    q = random_q(robot, np.random.default_rng(3))
    link = robot.link_names.index("right_arm_link7") if "right_arm_link7" in robot.link_names else -1
    name = robot.link_names[link]
    point = [0.01, -0.02, 0.03]
    J = robot.link_jacobian(q, name, point)
    assert J.shape == (6, robot.nq)
    h = 1e-6
    p = np.append(point, 1.0)
    for c in range(robot.nq):
        dq = np.zeros(robot.nq)
        dq[c] = h
        Xp, Xm = robot.link_poses(q + dq)[0][link], robot.link_poses(q - dq)[0][link]
        v = (Xp @ p - Xm @ p)[:3] / (2 * h)
        dR = (Xp[:3, :3] - Xm[:3, :3]) / (2 * h) @ robot.link_poses(q)[0][link][:3, :3].T
        w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
        assert np.abs(J[:3, c] - v).max() < 1e-6, robot.coordinate_names[c]
        assert np.abs(J[3:, c] - w).max() < 1e-6, robot.coordinate_names[c]


def test_hand_map_equals_the_cli_to_1e_12(robot):
    hand = egotwin.HandMap("manus_dg5f_egopi", robot, "right")
    assert hand.input == "manus"
    rng = np.random.default_rng(4)
    values = rng.uniform(-20, 90, size=(3, 20))
    result = hand.map(values)
    assert result.q.shape == (3, robot.nq) and result.clamped.dtype == bool and result.valid.all()
    names = robot.coordinate_names
    for row in range(3):
        out = json.loads(cli("map", "--mapping", "manus_dg5f_egopi", "--side", "right", "--robot", "r1pro_tesollo",
                             "--values", ",".join(repr(float(v)) for v in values[row]), "--json"))
        for joint in out["joints"]:
            c = names.index(joint["name"])
            assert abs(result.q[row, c] - joint["value"]) < 1e-12, joint["name"]
            assert bool(result.clamped[row, c]) == bool(joint["clamped"]), joint["name"]
            if "unclamped" in joint and "follows" not in joint:
                assert abs(result.unclamped[row, c] - joint["unclamped"]) < 1e-12, joint["name"]


def test_a_refused_sample_holds_the_last_targets(robot):
    hand = egotwin.HandMap("manus_dg5f_egopi", robot, "left")
    values = np.full((3, 20), 10.0)
    values[1, 5] = np.nan
    result = hand.map(values)
    assert result.valid.tolist() == [True, False, True]
    np.testing.assert_array_equal(result.q[1], result.q[0])


def test_bad_shapes_and_names_say_what_was_expected(robot):
    hand = egotwin.HandMap("manus_dg5f_egopi", robot, "right")
    with pytest.raises(ValueError, match=r"\(N, 20\)"):
        hand.map(np.zeros((2, 19)))
    with pytest.raises(ValueError, match="left' or 'right"):
        egotwin.HandMap("manus_dg5f_egopi", robot, "middle")
    with pytest.raises(Exception, match="r1pro_tesollo"):
        egotwin.Robot("no_such_robot")
    with pytest.raises(Exception, match="right_arm_link7|links"):
        robot.link_jacobian(robot.neutral(), "no_such_link")


def test_keypoints_to_angles_of_a_flat_hand_and_of_garbage():
    flat = np.zeros((21, 3))
    for finger in range(5):  # a flat right hand: fingers fanned along +x
        direction = np.array([np.cos(0.3 - 0.15 * finger), np.sin(0.3 - 0.15 * finger), 0.0])
        for k in range(4):
            flat[1 + 4 * finger + k] = (0.04 + 0.025 * k) * direction
    angles, ok = egotwin.keypoints_to_angles(np.stack([flat, np.zeros((21, 3))]), "right")
    assert angles.shape == (2, 20) and ok.tolist() == [True, False]
    assert np.all(angles[1] == 0)
    with pytest.raises(ValueError, match=r"\(N, 21, 3\)"):
        egotwin.keypoints_to_angles(np.zeros((4, 20, 3)), "right")


def test_arm_ik_reaches_its_own_forward_pose(robot):
    arm = egotwin.ArmIk(robot, "right")
    rng = np.random.default_rng(5)
    q = random_q(robot, rng)
    target = arm.forward(q)
    solved, success, pos_err, rot_err, iterations = arm.solve(target, arm.posture)
    assert success and pos_err < 1e-4 and rot_err < 1e-3
    np.testing.assert_allclose(arm.forward(solved), target, atol=1e-4)
    untouched = np.setdiff1d(np.arange(robot.nq), arm.coordinates)
    np.testing.assert_array_equal(solved[untouched], arm.posture[untouched])


def test_self_collision_of_a_batch(robot):
    audit = egotwin.CollisionAudit(robot)
    assert len(audit.pairs) > 0 and {k for _, _, k in audit.pairs} <= {
        "finger-finger", "finger-palm", "hand-hand", "hand-body"}
    neutral = robot.neutral()
    far = egotwin.check_self_collision(audit, neutral, margin=10.0)  # every pair within 10 m
    assert far.frame.size == len(audit.pairs) and np.all(far.frame == 0)
    assert sorted(far.pair.tolist()) == list(range(len(audit.pairs)))
    np.testing.assert_allclose(np.linalg.norm(far.p_a - far.p_b, axis=1), np.abs(far.distance), atol=1e-9)
    near = egotwin.check_self_collision(audit, np.stack([neutral, neutral]), margin=0.0)
    assert np.all(near.distance < 0) and np.all(near.depth > 0) if near.frame.size else True


@pytest.mark.skipif(LOGS is None, reason="EGOTWIN_ASSETS not set")
def test_audit_equals_the_cli(tmp_path):
    log = str(LOGS / "synthetic_hand_exercise.jsonl")
    cli("audit", log, "--out", str(tmp_path / "cli"))
    report = egotwin.audit(log, tmp_path / "py")
    expected = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert report == expected
    assert (tmp_path / "py" / "frames.csv").read_bytes() == (tmp_path / "cli" / "frames.csv").read_bytes()


@pytest.mark.skipif(LOGS is None, reason="EGOTWIN_ASSETS not set")
def test_replay_arrays_match_the_cli_trajectory(tmp_path, robot):
    log = str(LOGS / "synthetic_hand_exercise.jsonl")
    result = egotwin.replay(log, physics=False, out=tmp_path / "py")
    cli("replay", log, "--out", str(tmp_path / "cli"), "--no-physics")
    assert (tmp_path / "py" / "trajectory.csv").read_bytes() == (tmp_path / "cli" / "trajectory.csv").read_bytes()
    n = result.summary["frames"]
    assert result.q_target.shape == (n, robot.nq) and result.t.shape == (n,)
    assert result.X_head_wrist_target.shape == (n, 2, 4, 4) and result.ik_success.dtype == bool
    np.testing.assert_array_equal(result.q_target, result.q_achieved)  # kinematic
    assert result.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())


@pytest.mark.skipif(LOGS is None, reason="EGOTWIN_ASSETS not set")
def test_long_calls_release_the_gil():
    log = str(LOGS / "synthetic_boxing.jsonl")
    ticks = []
    worker = threading.Thread(target=lambda: egotwin.replay(log, physics=False))
    worker.start()
    while worker.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    assert len(ticks) > 20  # this thread ran while the replay did


def test_renderer_gives_numpy_images(robot):
    if not hasattr(egotwin, "Renderer"):
        pytest.skip("a build without EGL")
    renderer = egotwin.Renderer(robot)
    posture = egotwin.ArmIk(robot, "right").posture  # the arms raised in front of the head
    view = renderer.render(posture, "ego")
    h, w = view.color.shape[:2]
    assert view.color.shape == (h, w, 3) and view.color.dtype == np.uint8
    assert view.depth.shape == (h, w) and view.depth.dtype == np.float32
    assert view.segmentation.shape == (h, w) and view.segmentation.dtype == np.uint16
    hit = view.depth > 0
    assert hit.any() and np.all(view.depth[hit] < 20)
    assert view.segmentation[hit].max() < len(view.segment_names)
    assert view.color.flags["OWNDATA"] is False  # the C++ buffer, not a copy


def test_the_package_carries_type_stubs():
    here = Path(egotwin.__file__).parent
    assert (here / "_core.pyi").is_file() and (here / "py.typed").is_file()
    assert "class Robot" in (here / "_core.pyi").read_text()


def test_human_hand_keypoints_round_trip_through_keypoints_to_angles():
    rng = np.random.default_rng(6)
    angles = np.zeros((8, 20))
    angles[:, 0:4] = rng.uniform(0.1, 0.5, (8, 4))  # thumb
    for i in range(4, 20):
        angles[:, i] = rng.uniform(-0.2, 0.2, 8) if i % 4 == 0 else rng.uniform(0.1, 1.0, 8)
    for side in ("left", "right"):
        keypoints = egotwin.human_hand_keypoints(angles, side)
        assert keypoints.shape == (8, 21, 3)
        back, ok = egotwin.keypoints_to_angles(keypoints, side)
        assert ok.all() and np.abs(back - angles).max() < 1e-9


def test_fingertip_retargeter_follows_a_hand_within_the_limits(robot):
    angles = np.tile(np.linspace(0.0, 0.8, 20), (6, 1))
    angles[:, ::4] = 0.05
    result = egotwin.FingertipRetargeter(robot, "right").retarget(egotwin.human_hand_keypoints(angles, "right"))
    assert result.q.shape == (6, robot.nq) and result.success.all()
    assert np.all(result.residual < 0.03)  # m: human tips are never matched exactly
    assert np.all(result.q >= robot.q_lower - 1e-12) and np.all(result.q <= robot.q_upper + 1e-12)
