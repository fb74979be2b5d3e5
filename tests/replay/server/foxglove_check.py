#!/usr/bin/env python3
"""`egotwin serve` as Foxglove sees it: a client written to the published
protocol (foxglove.websocket.v1, github.com/foxglove/ws-protocol
docs/spec.md) with `websockets`, not with our code.

usage: foxglove_check.py EGOTWIN DATA_ROOT

Starts the server with a token, then
  - refuses a connection to / without Foxglove's subprotocol, and one
    without the token; takes one with the token as ?token=;
  - reads serverInfo, then an advertise;
  - opens a teleop stream on /v1/stream: the Foxglove client is advertised
    its four channels, subscribes to them, gets the URDF at once, and a
    FrameTransforms, a JointState and a SceneUpdate per answered sample,
    each a Message Data frame (opcode 1, its subscription id, a wall-clock
    time); the joint positions equal the stream's own answers;
  - closes the stream: the channels are unadvertised;
  - submits a replay job: while it runs its robot is advertised under
    /jobs/<id>/, a subscription to its transforms receives them, and its
    channels go when the job is done.
Exits 77 (ctest: skipped), saying why, without the websockets package.
"""
import asyncio
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile
import time

try:
    import websockets
except ImportError:
    print("SKIP: this python has no websockets (Debian's python3-websockets)")
    sys.exit(77)

PROTOCOL = "foxglove.websocket.v1"
SAMPLES = 30


def sample(k):
    glove = [10 + 30 * math.sin(0.1 * k + j) for j in range(20)]
    return {"type": "sample", "t": 0.01 * k, "glove_right": glove,
            "controller_right": {"p": [0.25, -0.25, -0.35 + 0.001 * k], "q": [0, 0, 0, 1]}}


async def refused(uri, **kw):
    try:
        async with websockets.connect(uri, open_timeout=5, **kw):
            return False
    except (websockets.exceptions.InvalidStatusCode, websockets.exceptions.InvalidHandshake,
            websockets.exceptions.NegotiationError):
        return True


async def run(port, token, failures):
    base = f"ws://127.0.0.1:{port}"
    if not await refused(f"{base}/?token={token}"):
        failures.append("a connection to / without the Foxglove subprotocol was taken")
    if not await refused(f"{base}/", subprotocols=[PROTOCOL]):
        failures.append("a Foxglove connection without the token was taken")
    async with websockets.connect(f"{base}/?token={token}", subprotocols=[PROTOCOL], open_timeout=10,
                                  max_size=None) as fox:
        if fox.subprotocol != PROTOCOL:
            failures.append(f"subprotocol {fox.subprotocol!r}")
        info = json.loads(await asyncio.wait_for(fox.recv(), 5))
        if info.get("op") != "serverInfo" or "capabilities" not in info:
            failures.append(f"first message {info}")
        first = json.loads(await asyncio.wait_for(fox.recv(), 5))
        if first.get("op") != "advertise":
            failures.append(f"second message {first}")

        async with websockets.connect(f"{base}/v1/stream", extra_headers={"Authorization": f"Bearer {token}"},
                                      open_timeout=10, max_size=None) as stream:
            await stream.send(json.dumps({"type": "open"}))
            opened = json.loads(await asyncio.wait_for(stream.recv(), 60))
            if opened.get("type") != "opened":
                failures.append(f"stream: {opened}")
                return
            want = {f"/streams/1/{t}": s for t, s in (("robot_description", "std_msgs/String"),
                                                       ("tf", "foxglove.FrameTransforms"),
                                                       ("joint_targets", "sensor_msgs/JointState"),
                                                       ("contacts", "foxglove.SceneUpdate"))}
            channels = {}
            deadline = time.time() + 10
            while time.time() < deadline and not all(t in channels for t in want):
                adv = json.loads(await asyncio.wait_for(fox.recv(), 10))
                if adv.get("op") == "advertise":
                    channels.update({c["topic"]: c for c in adv["channels"]})
            for topic, schema in want.items():
                c = channels.get(topic)
                if not c or c["schemaName"] != schema or c["encoding"] != "json" or not json.loads(c["schema"]):
                    failures.append(f"advertise: {topic}: {c}")
            if failures:
                return
            subs = {10 + i: channels[t]["id"] for i, t in enumerate(want)}
            topic_of = {sid: t for sid, t in zip(subs, want)}
            await fox.send(json.dumps({"op": "subscribe",
                                       "subscriptions": [{"id": s, "channelId": c} for s, c in subs.items()]}))
            await asyncio.sleep(0.3)
            answers = []
            for k in range(SAMPLES):
                await stream.send(json.dumps(sample(k)))
                while True:
                    m = json.loads(await asyncio.wait_for(stream.recv(), 30))
                    if m.get("type") == "targets":
                        answers.append(m)
                        break
            got = {t: [] for t in want}
            deadline = time.time() + 20
            while time.time() < deadline and (
                    any(len(got[f"/streams/1/{t}"]) < len(answers) for t in ("tf", "joint_targets", "contacts"))
                    or not got["/streams/1/robot_description"]):
                msg = await asyncio.wait_for(fox.recv(), 20)
                if isinstance(msg, str):
                    continue
                op, sid, ns = struct.unpack_from("<BIQ", msg)
                if op != 1 or sid not in topic_of:
                    failures.append(f"binary frame opcode {op}, subscription {sid}")
                    continue
                if abs(ns / 1e9 - time.time()) > 60:
                    failures.append(f"timestamp {ns} is not the wall clock")
                got[topic_of[sid]].append(json.loads(msg[13:]))
            if not got["/streams/1/robot_description"] or "<robot" not in got["/streams/1/robot_description"][0]["data"]:
                failures.append("no URDF on robot_description after subscribing")
            for t in ("tf", "joint_targets", "contacts"):
                n = len(got[f"/streams/1/{t}"])
                if n < len(answers):
                    failures.append(f"{t}: {n} messages for {len(answers)} answers")
            # The last answer's right arm and hand against the last JointState.
            states = got["/streams/1/joint_targets"]
            if states and answers:
                q = dict(zip(states[-1]["name"], states[-1]["position"]))
                names, last = opened["joints"], answers[-1]
                worst = 0.0
                for part, key in (("arm", "arm_q"), ("hand", "hand_q")):
                    for name, value in zip(names[part]["right"], last[key]["right"]):
                        worst = max(worst, abs(q.get(name, float("nan")) - value))
                if not worst <= 1e-9:
                    failures.append(f"joint_targets differ from the stream's answer by {worst}")
            tfs = got["/streams/1/tf"]
            if tfs and len(tfs[-1]["transforms"]) < 10:
                failures.append(f"tf: {len(tfs[-1]['transforms'])} transforms")
        # The stream closed: its channels go.
        deadline = time.time() + 10
        gone = None
        while time.time() < deadline and gone is None:
            msg = await asyncio.wait_for(fox.recv(), 10)
            if isinstance(msg, str) and json.loads(msg).get("op") == "unadvertise":
                gone = set(json.loads(msg)["channelIds"])
        if gone != set(subs.values()):
            failures.append(f"unadvertised {gone}, advertised {set(subs.values())}")
        print(f"foxglove: {len(answers)} answers; received "
              + ", ".join(f"{t.split('/')[-1]} {len(v)}" for t, v in got.items()))
        # A running job shows too.
        body = json.dumps({"kind": "replay", "log": "logs/synthetic_boxing.jsonl"}).encode()
        reader, writer = await asyncio.open_connection("127.0.0.1", port)
        writer.write(b"POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " + token.encode() +
                     b"\r\nContent-Type: application/json\r\nContent-Length: " + str(len(body)).encode() +
                     b"\r\n\r\n" + body)
        await writer.drain()
        answer = (await asyncio.wait_for(reader.read(), 10)).decode()
        writer.close()
        job = re.search(r'"id":\s*"([^"]+)"', answer)
        if " 201 " not in answer.split("\r\n")[0] or not job:
            failures.append(f"job submission: {answer[:200]}")
            return
        job_tf, frames, job_gone = None, 0, False
        deadline = time.time() + 120
        while time.time() < deadline and not job_gone:
            msg = await asyncio.wait_for(fox.recv(), 120)
            if isinstance(msg, str):
                m = json.loads(msg)
                if m.get("op") == "advertise":
                    for c in m["channels"]:
                        if c["topic"] == f"/jobs/{job.group(1)}/tf":
                            job_tf = c["id"]
                            await fox.send(json.dumps({"op": "subscribe",
                                                       "subscriptions": [{"id": 99, "channelId": job_tf}]}))
                elif m.get("op") == "unadvertise" and job_tf in m["channelIds"]:
                    job_gone = True
            elif struct.unpack_from("<BI", msg) == (1, 99):
                frames += len(json.loads(msg[13:])["transforms"]) > 10
        if job_tf is None or frames < 1 or not job_gone:
            failures.append(f"job {job.group(1)}: tf channel {job_tf}, {frames} frames received, "
                            f"unadvertised {job_gone}")
        print(f"foxglove: job {job.group(1)}: {frames} frames of its robot while it ran")


def main():
    egotwin, data_root = sys.argv[1:3]
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        token = "fox-" + os.urandom(8).hex()
        token_file = os.path.join(tmp, "token")
        open(token_file, "w").write(token + "\n")
        server = subprocess.Popen([egotwin, "serve", "--listen", "127.0.0.1:0", "--data-root", data_root,
                                   "--state-dir", os.path.join(tmp, "state"), "--workers", "1",
                                   "--token-file", token_file],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            banner = server.stdout.readline()
            m = re.search(r"listening on http://127\.0\.0\.1:(\d+)", banner)
            if not m:
                print(f"FAIL: no banner from egotwin serve: {banner!r}")
                return 1
            asyncio.run(asyncio.wait_for(run(int(m.group(1)), token, failures), 180))
        finally:
            server.terminate()
            server.wait(10)
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures))
        return 1
    print("OK: the Foxglove protocol as published: subprotocol, token, serverInfo, advertise, subscribe, "
          "Message Data, unadvertise")
    return 0


if __name__ == "__main__":
    sys.exit(main())
