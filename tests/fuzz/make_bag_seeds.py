"""Seeds for fuzz_rosbag: small ROS 2 bags written by rosbags (PyPI), one of
each container and compression the importer reads, and one with a MANUS
glove type whose definition only the bag holds.

usage: make_bag_seeds.py OUT_DIR   (in scripts/python-envs.sh's rosbag-tests venv)
"""
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

out = Path(sys.argv[1])
out.mkdir(parents=True, exist_ok=True)
ts = get_typestore(Stores.ROS2_HUMBLE)
ts.register(get_types_from_msg("string type\nfloat32 value\n", "manus_ros2_msgs/msg/ManusErgonomics"))
ts.register(get_types_from_msg("int32 glove_id\nstring side\nmanus_ros2_msgs/ManusErgonomics[] ergonomics\n",
                               "manus_ros2_msgs/msg/ManusGlove"))
T = ts.types
Header, Time = T["std_msgs/msg/Header"], T["builtin_interfaces/msg/Time"]
JointState, PoseStamped = T["sensor_msgs/msg/JointState"], T["geometry_msgs/msg/PoseStamped"]
Pose, Point, Quat = T["geometry_msgs/msg/Pose"], T["geometry_msgs/msg/Point"], T["geometry_msgs/msg/Quaternion"]
Glove, Ergo = T["manus_ros2_msgs/msg/ManusGlove"], T["manus_ros2_msgs/msg/ManusErgonomics"]
NAMES = ["ThumbMCPSpread", "ThumbMCPStretch", "ThumbPIPStretch", "ThumbDIPStretch"] + [
    f + k for f in ("Index", "Middle", "Ring", "Pinky") for k in ("Spread", "MCPStretch", "PIPStretch", "DIPStretch")]

for kind in ("mcap", "mcap-zstd", "db3", "db3-message"):
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "bag"
        w = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP if kind.startswith("mcap") else StoragePlugin.SQLITE3)
        if kind == "mcap-zstd":
            w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        if kind == "db3-message":
            w.set_compression(CompressionMode.MESSAGE, CompressionFormat.ZSTD)
        with w:
            js = w.add_connection("/joint_states", "sensor_msgs/msg/JointState", typestore=ts)
            pose = w.add_connection("/quest/head", "geometry_msgs/msg/PoseStamped", typestore=ts)
            glove = w.add_connection("/manus_glove_0", "manus_ros2_msgs/msg/ManusGlove", typestore=ts)
            for i in range(5):
                ns = 10**9 + i * 10**7
                h = Header(stamp=Time(sec=1, nanosec=i * 10**7), frame_id="world")
                w.write(js, ns, ts.serialize_cdr(JointState(header=h, name=["a", "b"], position=np.array([0.1 * i, -0.1]),
                        velocity=np.array([], dtype=np.float64), effort=np.array([], dtype=np.float64)),
                        "sensor_msgs/msg/JointState"))
                w.write(pose, ns, ts.serialize_cdr(PoseStamped(header=h, pose=Pose(position=Point(x=0.1, y=0.0, z=1.5),
                        orientation=Quat(x=0.0, y=0.0, z=0.0, w=1.0))), "geometry_msgs/msg/PoseStamped"))
                w.write(glove, ns, ts.serialize_cdr(Glove(glove_id=1, side="Left",
                        ergonomics=[Ergo(type=n, value=np.float32(3 * i)) for n in NAMES]), "manus_ros2_msgs/msg/ManusGlove"))
        files = [f for f in bag.iterdir() if f.suffix in (".mcap", ".db3")]
        shutil.copy(files[0], out / f"{kind}{files[0].suffix}")
print(f"wrote {len(list(out.iterdir()))} seeds into {out}")
