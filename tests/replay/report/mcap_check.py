"""`egotwin replay --mcap` read back by the `mcap` package (PyPI), not by us.

usage: mcap_check.py PYTHON EGOTWIN_EXE LOG

PYTHON is a venv's interpreter with mcap (scripts/python-envs.sh's
mcap-tests). Replays LOG with --out and --mcap, then in that interpreter
reads the file with mcap's reader: the summary's statistics, every schema
and message decoded (JSON against its JSON schema's fields), at least one
message per replay frame on /tf and /joint_states, every link in each
frame's transforms, the URDF on /robot_description, and the joint states
equal to trajectory.csv's achieved values (1e-8: its 9 digits). Exits 77
(ctest: skipped), saying why, where the venv lacks mcap.
"""
import os
import subprocess
import sys
import tempfile

READER = r'''
import csv, json, sys
from mcap.reader import make_reader
path, trajectory = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(trajectory)))
failures = []
with open(path, "rb") as f:
    reader = make_reader(f)
    summary = reader.get_summary()
    if summary is None or summary.statistics is None:
        failures.append("no summary statistics")
    schemas = {s.name: json.loads(s.data) for s in summary.schemas.values()}
    for name in ("std_msgs/String", "foxglove.FrameTransforms", "sensor_msgs/JointState"):
        if name not in schemas:
            failures.append(f"no schema {name}")
    counts, links, urdf, joints = {}, None, "", []
    for schema, channel, message in reader.iter_messages():
        data = json.loads(message.data)
        props = schemas[schema.name]["properties"]
        missing = [k for k in props if k not in data]
        if missing:
            failures.append(f"{channel.topic}: fields {missing} of {schema.name} missing")
        counts[channel.topic] = counts.get(channel.topic, 0) + 1
        if channel.topic == "/tf":
            children = {t["child_frame_id"] for t in data["transforms"]}
            links = children if links is None else links
            if children != links:
                failures.append("a frame's transforms name other links")
        elif channel.topic == "/robot_description":
            urdf = data["data"]
        elif channel.topic == "/joint_states":
            joints.append(data)
frames = len(rows)
for topic in ("/tf", "/joint_states", "/joint_targets"):
    if counts.get(topic, 0) < frames:
        failures.append(f"{topic}: {counts.get(topic, 0)} messages for {frames} frames")
if "<robot" not in urdf:
    failures.append("no URDF on /robot_description")
if summary.statistics.message_count != sum(counts.values()):
    failures.append(f"statistics count {summary.statistics.message_count}, read {sum(counts.values())}")
worst = 0.0
for row, js in zip(rows, joints):
    for name, value in zip(js["name"], js["position"]):
        worst = max(worst, abs(float(row[name + ".achieved"]) - value))
if worst > 1e-8:
    failures.append(f"joint states differ from trajectory.csv by {worst}")
for f in failures:
    print("FAIL:", f)
if not failures:
    print(f"ok: {sum(counts.values())} messages on {len(counts)} topics, {frames} frames, {len(links)} links, "
          f"joint states within {worst:.1e} of trajectory.csv")
sys.exit(1 if failures else 0)
'''


def main() -> int:
    python, exe, log = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    if not os.access(python, os.X_OK):
        print(f"skipped: no venv python at {python} (run scripts/python-envs.sh BUILD_DIR)")
        return 77
    if subprocess.run([python, "-c", "import mcap"], capture_output=True).returncode != 0:
        print(f"skipped: {python} cannot import mcap")
        return 77
    with tempfile.TemporaryDirectory(prefix="egotwin-mcap-") as tmp:
        mcap = os.path.join(tmp, "run.mcap")
        r = subprocess.run([exe, "replay", log, "--out", os.path.join(tmp, "out"), "--mcap", mcap],
                           capture_output=True, text=True)
        if r.returncode != 0:
            print(f"FAIL: egotwin replay --mcap: {r.stdout}{r.stderr}")
            return 1
        return subprocess.call([python, "-c", READER, mcap, os.path.join(tmp, "out", "trajectory.csv")])


if __name__ == "__main__":
    sys.exit(main())
