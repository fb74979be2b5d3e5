"""`egotwin replay --mcap` and `egotwin audit --mcap` read back by the `mcap`
package (PyPI), not by us.

usage: mcap_check.py PYTHON EGOTWIN_EXE LOG

PYTHON is a venv's interpreter with mcap (scripts/python-envs.sh's
mcap-tests). Replays LOG with --out and --mcap, then in that interpreter
reads the file with mcap's reader: the summary's statistics, every schema
and message decoded (JSON against its JSON schema's fields), at least one
message per replay frame on /tf and /joint_states, every link in each
frame's transforms, the URDF on /robot_description, and the joint states
equal to trajectory.csv's achieved values (1e-8: its 9 digits). Then audits LOG with two mappings and --mcap: per
mapping a foxglove.SceneUpdate and an egotwin.AuditFigures message per
audited frame, the figures equal to frames.csv's (deepest penetration to
its 9 digits), a red sphere per overlapping pair, the robot on /tf for
every frame. Then renders LOG's first second with --mcap (where this
egotwin renders): one foxglove.CompressedImage JPEG per rendered frame per
camera, beside the robot's messages. Exits 77
(ctest: skipped), saying why, where the venv lacks mcap.
"""
import json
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

AUDIT_READER = r'''
import csv, json, sys
from mcap.reader import make_reader
path, frames_csv = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(frames_csv)))
failures = []
figures, spheres, tf = {}, {}, 0
with open(path, "rb") as f:
    reader = make_reader(f)
    summary = reader.get_summary()
    names = {s.name for s in summary.schemas.values()}
    for name in ("foxglove.SceneUpdate", "egotwin.AuditFigures", "foxglove.FrameTransforms"):
        if name not in names:
            failures.append(f"no schema {name}")
    for schema, channel, message in reader.iter_messages(log_time_order=False):
        data = json.loads(message.data)
        if channel.topic == "/tf":
            tf += 1
        elif channel.topic.endswith("/figures"):
            figures.setdefault(data["mapping"], []).append(data)
        elif channel.topic.endswith("/contacts"):
            mapping = channel.topic.split("/")[2]
            entity = data["entities"][0]
            for key in ("spheres", "cubes", "lines", "texts", "arrows", "cylinders", "triangles", "models"):
                if key not in entity:
                    failures.append(f"{channel.topic}: entity without {key}")
            for sp in entity["spheres"]:
                if sp["color"]["r"] != 1 or sp["size"]["x"] < 0.002:
                    failures.append(f"{channel.topic}: sphere {sp}")
            spheres.setdefault(mapping, []).append(len(entity["spheres"]))
by_mapping = {}
for r in rows:
    by_mapping.setdefault(r["mapping"], []).append(r)
if set(by_mapping) != set(figures):
    failures.append(f"mappings {sorted(figures)} in the file, {sorted(by_mapping)} in frames.csv")
worst = 0.0
for mapping, mrows in by_mapping.items():
    got = figures.get(mapping, [])
    if len(got) != len(mrows):
        failures.append(f"{mapping}: {len(got)} figures for {len(mrows)} audited frames")
    for r, g in zip(mrows, got):
        worst = max(worst, abs(float(r["max_depth_m"]) - g["max_depth_m"]) / max(1e-12, abs(g["max_depth_m"])))
        if (g["max_depth_m"] > 0) != (g["contacts"] > 0):
            failures.append(f"{mapping} frame {g['frame']}: {g['contacts']} contacts at depth {g['max_depth_m']}")
    if [g["contacts"] for g in got] != spheres.get(mapping, []):
        failures.append(f"{mapping}: spheres per frame differ from the figures' contact counts")
if worst > 1e-8:
    failures.append(f"depths differ from frames.csv by {worst:.2g} (relative)")
frames = len(next(iter(by_mapping.values()), []))
if tf < frames:
    failures.append(f"/tf: {tf} messages for {frames} frames")
for f in failures:
    print("FAIL:", f)
if not failures:
    print(f"ok: audit of {len(figures)} mappings, {frames} frames each, "
          f"{sum(sum(v) for v in spheres.values())} contact markers, depths as frames.csv's")
sys.exit(1 if failures else 0)
'''

RENDER_READER = r'''
import base64, json, sys
from mcap.reader import make_reader
path, rendered = sys.argv[1], int(sys.argv[2])
images, tf, failures = {}, 0, []
with open(path, "rb") as f:
    for schema, channel, message in make_reader(f).iter_messages():
        if channel.topic == "/tf":
            tf += 1
        if schema.name != "foxglove.CompressedImage":
            continue
        data = json.loads(message.data)
        jpeg = base64.b64decode(data["data"])
        if data["format"] != "jpeg" or jpeg[:2] != b"\xff\xd8" or jpeg[-2:] != b"\xff\xd9":
            failures.append(f"{channel.topic}: not a whole JPEG")
        images[channel.topic] = images.get(channel.topic, 0) + 1
if len(images) < 3 or any(n != rendered for n in images.values()):
    failures.append(f"images per camera {images}, {rendered} frames rendered")
if tf < rendered:
    failures.append(f"/tf: {tf} messages")
for f in failures:
    print("FAIL:", f)
if not failures:
    print(f"ok: render: {rendered} JPEGs on each of {sorted(images)}, {tf} robot frames")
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
        rc = subprocess.call([python, "-c", READER, mcap, os.path.join(tmp, "out", "trajectory.csv")])
        audit_mcap = os.path.join(tmp, "audit.mcap")
        r = subprocess.run([exe, "audit", log, "--out", os.path.join(tmp, "audit"), "--mcap", audit_mcap,
                            "--mapping", "manus_dg5f_egopi,manus_dg5f_tesollo"], capture_output=True, text=True)
        if r.returncode != 0:
            print(f"FAIL: egotwin audit --mcap: {r.stdout}{r.stderr}")
            return 1
        rc |= subprocess.call([python, "-c", AUDIT_READER, audit_mcap, os.path.join(tmp, "audit", "frames.csv")])
        render_mcap = os.path.join(tmp, "render.mcap")
        r = subprocess.run([exe, "render", log, "--out", os.path.join(tmp, "render"), "--duration", "1",
                            "--every", "10", "--no-video", "--no-images", "--mcap", render_mcap],
                           capture_output=True, text=True)
        if r.returncode != 0 and ("without EGL" in r.stderr or "needs EGL" in r.stderr):
            print("render: skipped (" + r.stderr.strip().splitlines()[-1] + ")")
        elif r.returncode != 0:
            print(f"FAIL: egotwin render --mcap: {r.stdout}{r.stderr}")
            return 1
        else:
            rendered = json.load(open(os.path.join(tmp, "render", "summary.json")))["frames"]
            rc |= subprocess.call([python, "-c", RENDER_READER, render_mcap, str(rendered)])
        return rc


if __name__ == "__main__":
    sys.exit(main())
