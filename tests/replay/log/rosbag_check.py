"""ROS 2 bags written by `rosbags` (PyPI), read back by `egotwin import`.

usage: rosbag_check.py PYTHON EGOTWIN_EXE ASSETS

PYTHON is a venv's interpreter with rosbags and mcap (scripts/python-envs.sh's
rosbag-tests). In it, one recording is written as bags of every kind the
importer reads: MCAP (plain, zstd chunks from rosbags, lz4 chunks from the
mcap package), SQLite .db3 (plain, messages zstd-compressed, the file
zstd-compressed) and a bare .mcap file. The recording: 60 s of 100 Hz
sensor_msgs/JointState of the R1 Pro's arm joints, the headset and two
controllers as geometry_msgs/PoseStamped (the right one through /tf, in the
world, with controllers_relative_to: world), a left glove as
std_msgs/Float64MultiArray and a right glove as MANUS' ManusGlove.

Each bag is imported with a topic map, and every value of the native log is
compared with what was written, converted the way docs/log-format.md says
(ROS axes into OpenXR's, times from the first stamp): to 1e-9. One import is
then replayed (the twin's tracking of the real robot in summary.json) and
exported (2 s, LeRobot v3.0). Exits 77 (ctest: skipped), saying why, where
the venv lacks rosbags.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

WRITER = r'''
import json, math, sys
from pathlib import Path
import numpy as np
from rosbags.rosbag2 import Writer, StoragePlugin, CompressionMode, CompressionFormat
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

out, kind = Path(sys.argv[1]), sys.argv[2]
ts = get_typestore(Stores.ROS2_HUMBLE)
manus = {
    "manus_ros2_msgs/msg/ManusRawNode":
        "int32 node_id\nint32 parent_node_id\nstring joint_type\nstring chain_type\ngeometry_msgs/Pose pose\n",
    "manus_ros2_msgs/msg/ManusErgonomics": "string type\nfloat32 value\n",
    "manus_ros2_msgs/msg/ManusGlove":
        "int32 glove_id\nstring side\nint32 raw_node_count\nmanus_ros2_msgs/ManusRawNode[] raw_nodes\n"
        "int32 ergonomics_count\nmanus_ros2_msgs/ManusErgonomics[] ergonomics\n"
        "geometry_msgs/Quaternion raw_sensor_orientation\nint32 raw_sensor_count\ngeometry_msgs/Pose[] raw_sensor\n",
}
for name, text in manus.items():
    ts.register(get_types_from_msg(text, name))
T = ts.types
Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
Pose, Point, Quat = T["geometry_msgs/msg/Pose"], T["geometry_msgs/msg/Point"], T["geometry_msgs/msg/Quaternion"]
PoseStamped, TFMessage = T["geometry_msgs/msg/PoseStamped"], T["tf2_msgs/msg/TFMessage"]
TransformStamped, Transform, Vector3 = (T["geometry_msgs/msg/TransformStamped"], T["geometry_msgs/msg/Transform"],
                                        T["geometry_msgs/msg/Vector3"])
JointState, F64 = T["sensor_msgs/msg/JointState"], T["std_msgs/msg/Float64MultiArray"]
Layout, Dim = T["std_msgs/msg/MultiArrayLayout"], T["std_msgs/msg/MultiArrayDimension"]
Glove, Ergo = T["manus_ros2_msgs/msg/ManusGlove"], T["manus_ros2_msgs/msg/ManusErgonomics"]

JOINTS = [f"{s}_arm_joint{i}" for s in ("left", "right") for i in range(1, 8)]
SDK31 = ["ThumbMCPSpread", "ThumbMCPStretch", "ThumbPIPStretch", "ThumbDIPStretch"] + [
    f + k for f in ("Index", "Middle", "Ring", "Pinky") for k in ("Spread", "MCPStretch", "PIPStretch", "DIPStretch")]
T0 = 1_767_000_000 * 10**9 + 123_456_789  # ns: the first stamp
N = 6000                                    # 60 s at 100 Hz

def stamp(ns):
    return Header(stamp=Time(sec=ns // 10**9, nanosec=ns % 10**9), frame_id="world")

def quat(i, phase):
    a = 0.3 * math.sin(0.01 * i + phase)
    axis = np.array([math.sin(phase), math.cos(phase), 0.5])
    axis /= np.linalg.norm(axis)
    return [*(math.sin(a / 2) * axis), math.cos(a / 2)]

def pos(i, base):
    return [base[0] + 0.1 * math.sin(0.013 * i), base[1] + 0.05 * math.cos(0.007 * i), base[2] + 0.02 * math.sin(0.02 * i)]

messages, expected = [], {"joints": JOINTS, "robot": [], "headset": [], "left": [], "right_world": [],
                         "glove_left": [], "glove_right": [], "t0": T0}
for i in range(N):
    ns = T0 + i * 10_000_000
    q = [0.4 * math.sin(0.01 * i + j) for j in range(len(JOINTS))]
    messages.append(("/joint_states", ns, JointState(header=stamp(ns), name=JOINTS, position=np.array(q),
                                                     velocity=np.array([], dtype=np.float64),
                                                     effort=np.array([], dtype=np.float64))))
    expected["robot"].append([ns, q])
    h_ns, c_ns = ns + 2_000_000, ns + 5_000_000
    hp, hq = pos(i, (0.0, 0.0, 1.6)), quat(i, 0.2)
    messages.append(("/quest/head", h_ns, PoseStamped(header=stamp(h_ns),
        pose=Pose(position=Point(x=hp[0], y=hp[1], z=hp[2]), orientation=Quat(x=hq[0], y=hq[1], z=hq[2], w=hq[3])))))
    expected["headset"].append([h_ns, hp, hq])
    lp, lq = pos(i, (0.4, 0.2, -0.3)), quat(i, 1.1)
    messages.append(("/quest/left_controller", c_ns, PoseStamped(header=stamp(c_ns),
        pose=Pose(position=Point(x=lp[0], y=lp[1], z=lp[2]), orientation=Quat(x=lq[0], y=lq[1], z=lq[2], w=lq[3])))))
    expected["left"].append([c_ns, lp, lq])
    # The right controller in the world, on /tf beside a transform of another frame.
    rp, rq = pos(i, (0.4, -0.2, 1.3)), quat(i, 2.3)
    tf = TransformStamped(header=stamp(h_ns), child_frame_id="right_controller",
        transform=Transform(translation=Vector3(x=rp[0], y=rp[1], z=rp[2]), rotation=Quat(x=rq[0], y=rq[1], z=rq[2], w=rq[3])))
    other = TransformStamped(header=stamp(h_ns), child_frame_id="base_link",
        transform=Transform(translation=Vector3(x=1.0, y=2.0, z=3.0), rotation=Quat(x=0.0, y=0.0, z=0.0, w=1.0)))
    messages.append(("/tf", h_ns, TFMessage(transforms=[other, tf])))
    expected["right_world"].append([h_ns, rp, rq])
    gl = [20 * math.sin(0.02 * i + k) for k in range(20)]
    messages.append(("/glove/left", ns + 1_000_000, F64(layout=Layout(dim=[Dim(label="slot", size=20, stride=20)], data_offset=0),
                                                         data=np.array(gl))))
    expected["glove_left"].append([ns + 1_000_000, gl])
    gr = [float(np.float32(30 * math.cos(0.015 * i + k))) for k in range(20)]
    order = list(range(20))[::-1]  # any order: the names say which is which
    messages.append(("/manus_glove_0", ns + 1_000_000, Glove(glove_id=7, side="Right", raw_node_count=0, raw_nodes=[],
        ergonomics_count=20, ergonomics=[Ergo(type=SDK31[k], value=np.float32(gr[k])) for k in order],
        raw_sensor_orientation=Quat(x=0.0, y=0.0, z=0.0, w=1.0), raw_sensor_count=0, raw_sensor=[])))
    expected["glove_right"].append([ns + 1_000_000, gr])
types = {"/joint_states": "sensor_msgs/msg/JointState", "/quest/head": "geometry_msgs/msg/PoseStamped",
         "/quest/left_controller": "geometry_msgs/msg/PoseStamped", "/tf": "tf2_msgs/msg/TFMessage",
         "/glove/left": "std_msgs/msg/Float64MultiArray", "/manus_glove_0": "manus_ros2_msgs/msg/ManusGlove"}

if kind == "mcap-lz4":
    # The mcap package's writer with lz4 chunks, the messages serialised by rosbags.
    from mcap.writer import Writer as McapWriter, CompressionType
    out.mkdir(parents=True)
    with open(out / "bag.mcap", "wb") as f:
        w = McapWriter(f, compression=CompressionType.LZ4, chunk_size=64 * 1024)
        w.start(profile="ros2", library="rosbag_check")
        channels = {}
        for topic, msgtype in types.items():
            text, _ = ts.generate_msgdef(msgtype, ros_version=2)
            sid = w.register_schema(name=msgtype, encoding="ros2msg", data=text.encode())
            channels[topic] = w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid)
        for topic, ns, msg in messages:
            w.add_message(channels[topic], log_time=ns, publish_time=ns, data=bytes(ts.serialize_cdr(msg, types[topic])))
        w.finish()
else:
    storage = StoragePlugin.MCAP if kind.startswith("mcap") else StoragePlugin.SQLITE3
    writer = Writer(out, version=9, storage_plugin=storage)
    mode = {"mcap-zstd": CompressionMode.STORAGE, "db3-message": CompressionMode.MESSAGE,
            "db3-file": CompressionMode.FILE}.get(kind)
    if mode is not None:
        writer.set_compression(mode, CompressionFormat.ZSTD)
    with writer:
        conns = {topic: writer.add_connection(topic, msgtype, typestore=ts) for topic, msgtype in types.items()}
        for topic, ns, msg in messages:
            writer.write(conns[topic], ns, ts.serialize_cdr(msg, types[topic]))
json.dump(expected, open(str(out) + ".expected.json", "w"))
'''

TOPIC_MAP = """\
robot_state: /joint_states
headset: /quest/head
controller_left: /quest/left_controller
controller_right: {topic: /tf, child_frame: right_controller}
glove_left: /glove/left
gloves: [/manus_glove_0]
controllers_relative_to: world
"""


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, cmd))} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


# ROS REP 103 axes (x forward, y left, z up) into OpenXR's (x right, y up, -z forward).
R = [[0, -1, 0], [0, 0, 1], [-1, 0, 0]]


def mat(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def tr(a):
    return [list(r) for r in zip(*a)]


def apply(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def to_xr(p, M):
    return apply(R, p), mul(mul(R, M), tr(R))


def compare(name, got, want, failures, tol=1e-9):
    worst = max((abs(a - b) for a, b in zip(got, want)), default=0.0)
    if len(got) != len(want) or worst > tol:
        failures.append(f"{name}: {len(got)} values against {len(want)}, worst difference {worst:.3g}")
    return worst


def check_log(log_path, expected, failures):
    lines = [json.loads(l) for l in open(log_path)]
    by = {}
    for l in lines:
        key = l["type"] + ("_" + l["side"] if "side" in l else "")
        by.setdefault(key, []).append(l)
    t0 = expected["t0"]
    sec = lambda ns: (ns - t0) * 1e-9
    worst = 0.0
    joints = [l for l in lines if l["type"] == "robot_joints"]
    if not joints or joints[0]["names"] != expected["joints"]:
        failures.append(f"robot_joints: {joints[:1]} against {expected['joints']}")
    got = by.get("robot_state", [])
    flat_got = [v for s in got for v in [s["t"], *s["position"]]]
    flat_want = [v for ns, q in expected["robot"] for v in [sec(ns), *q]]
    worst = max(worst, compare("robot_state", flat_got, flat_want, failures))
    for key, want_key in (("glove_left", "glove_left"), ("glove_right", "glove_right")):
        flat_got = [v for s in by.get(key, []) for v in [s["t"], *s["values"]]]
        flat_want = [v for ns, g in expected[want_key] for v in [sec(ns), *g]]
        worst = max(worst, compare(key, flat_got, flat_want, failures))
    # The headset: world poses in OpenXR axes.
    heads = []
    for ns, p, q in expected["headset"]:
        heads.append((ns, p, mat(q)))
    flat_got, flat_want = [], []
    for s, (ns, p, M) in zip(by.get("headset", []), heads):
        pw, Mw = to_xr(p, M)
        flat_got += [s["t"], *s["p"], *sum(mat(s["q"]), [])]
        flat_want += [sec(ns), *pw, *sum(Mw, [])]
    worst = max(worst, compare("headset", flat_got, flat_want, failures))
    # Controllers relative to the headset at their own times (the headset
    # interpolated between its samples: slerp, linear in position).
    def head_at(ns):
        import bisect
        times = [h[0] for h in heads]
        k = bisect.bisect_left(times, ns)
        if k == 0:
            return heads[0][1], heads[0][2]
        if k == len(heads):
            return heads[-1][1], heads[-1][2]
        (n0, p0, M0), (n1, p1, M1) = heads[k - 1], heads[k]
        a = (ns - n0) / (n1 - n0)
        q0, q1 = quat_of(M0), quat_of(M1)
        return [(1 - a) * x + a * y for x, y in zip(p0, p1)], mat(slerp(q0, q1, a))
    for side, key in (("left", "controller_left"), ("right_world", "controller_right")):
        flat_got, flat_want = [], []
        for s, (ns, p, q) in zip(by.get(key, []), expected[side]):
            M = mat(q)
            hp, HM = head_at(ns)
            # The left controller's pose is in the world too: the map says
            # controllers_relative_to: world for both.
            rel_p = apply(tr(HM), [a - b for a, b in zip(p, hp)])
            rel_M = mul(tr(HM), M)
            pw, Mw = to_xr(rel_p, rel_M)
            flat_got += [s["t"], *s["p"], *sum(mat(s["q"]), [])]
            flat_want += [sec(ns), *pw, *sum(Mw, [])]
        if len(by.get(key, [])) != len(expected[side]):
            failures.append(f"{key}: {len(by.get(key, []))} samples against {len(expected[side])}")
        worst = max(worst, compare(key, flat_got, flat_want, failures))
    return worst


def quat_of(M):
    w = math.sqrt(max(0.0, 1 + M[0][0] + M[1][1] + M[2][2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + M[0][0] - M[1][1] - M[2][2])) / 2, M[2][1] - M[1][2])
    y = math.copysign(math.sqrt(max(0.0, 1 - M[0][0] + M[1][1] - M[2][2])) / 2, M[0][2] - M[2][0])
    z = math.copysign(math.sqrt(max(0.0, 1 - M[0][0] - M[1][1] + M[2][2])) / 2, M[1][0] - M[0][1])
    return [x, y, z, w]


def slerp(q0, q1, a):
    d = sum(x * y for x, y in zip(q0, q1))
    if d < 0:
        q1, d = [-x for x in q1], -d
    if d > 0.9995:
        q = [(1 - a) * x + a * y for x, y in zip(q0, q1)]
    else:
        th = math.acos(d)
        q = [(math.sin((1 - a) * th) * x + math.sin(a * th) * y) / math.sin(th) for x, y in zip(q0, q1)]
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def main():
    python, egotwin, assets = sys.argv[1:4]
    if not os.path.exists(python):
        print(f"SKIP: no {python} (scripts/python-envs.sh BUILD_DIR builds the rosbag-tests venv)")
        sys.exit(77)
    probe = subprocess.run([python, "-c", "import rosbags, mcap"], capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"SKIP: {python} lacks rosbags or mcap: {probe.stderr.strip()}")
        sys.exit(77)
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        topic_map = os.path.join(tmp, "topics.yaml")
        open(topic_map, "w").write(TOPIC_MAP)
        kinds = ["mcap", "mcap-zstd", "mcap-lz4", "db3", "db3-message", "db3-file"]
        for kind in kinds:
            bag = os.path.join(tmp, kind)
            run([python, "-c", WRITER, bag, kind])
            expected = json.load(open(bag + ".expected.json"))
            log = os.path.join(tmp, kind + ".jsonl")
            run([egotwin, "import", bag, "--topic-map", topic_map, "--out", log])
            before = len(failures)
            worst = check_log(log, expected, failures)
            print(f"{kind}: every value within {worst:.2g} of what rosbags wrote"
                  if len(failures) == before else f"{kind}: FAILED")
        # A bare .mcap file, without its folder's metadata.yaml.
        bare = [os.path.join(tmp, "mcap", f) for f in os.listdir(os.path.join(tmp, "mcap")) if f.endswith(".mcap")]
        log = os.path.join(tmp, "bare.jsonl")
        run([egotwin, "import", bare[0], "--topic-map", topic_map, "--out", log])
        check_log(log, json.load(open(os.path.join(tmp, "mcap.expected.json"))), failures)
        # inspect-log lists the bag's topics with their types and rates.
        r = run([egotwin, "inspect-log", os.path.join(tmp, "db3"), "--topic-map", topic_map, "--json"])
        report = json.loads(r.stdout)
        topics = {t["name"]: t for t in report.get("bag_topics", [])}
        for name in ("/joint_states", "/tf", "/manus_glove_0"):
            t = topics.get(name)
            if not t or t["messages"] != 6000 or abs(t["rate_hz"] - 100) > 0.01:
                failures.append(f"inspect-log: topic {name}: {t}")
        # Replay: the twin against the real robot; then a short export.
        out = os.path.join(tmp, "replay")
        run([egotwin, "replay", os.path.join(tmp, "mcap.jsonl"), "--out", out])
        summary = json.load(open(os.path.join(out, "summary.json")))
        real = summary.get("robot_tracking")
        if not real or len(real.get("joints", {})) != 14 or not all(
                math.isfinite(j["twin_rms"]) and j["twin_max"] >= j["twin_rms"] and j["target_max"] >= j["target_rms"]
                for j in real["joints"].values()) or real["frames"] < 5000:
            failures.append(f"replay: robot_tracking {real}")
        run([egotwin, "export", os.path.join(tmp, "mcap.jsonl"), "--out", os.path.join(tmp, "dataset"),
             "--duration", "2", "--cameras", "ego"])
        if not os.path.exists(os.path.join(tmp, "dataset", "meta", "info.json")):
            failures.append("export: no meta/info.json")
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures[:30]))
        sys.exit(1)
    print("OK: six bag kinds imported to 1e-9, inspected, replayed against the robot and exported")


if __name__ == "__main__":
    main()
