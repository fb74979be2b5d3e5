"""A /v1/stream client for the server tests (python3-websockets).

usage: stream_client.py URL MODE [TOKEN]
  session   open, then 20 samples, each answered before the next is sent
  burst     open, then 200 samples at once; every one answered or dropped
  watchdog  open, 5 samples, silence until the watchdog speaks, 1 more
  frames    open asking for ego frames every 5 answers, 20 samples, each
            answered before the next is sent; the frames' JPEG headers
  repair    open with repair on, then 20 fist samples (every flex at 90 deg),
            each answered before the next is sent; every answer's repair and
            deepest collision
Prints one JSON object with what it saw; exits 1 on a protocol error.
"""
import asyncio
import base64
import json
import math
import sys

import websockets


def sample(t, i, open_hand=False):
    # A slow finger curl (or an open hand) and a controller in front of the
    # headset (OpenXR: -z ahead).
    curl = 0.0 if open_hand else 30 + 20 * math.sin(0.3 * i)
    glove = ([20.0] + [0.0] * 19) if open_hand else [0.0, 10.0, 20.0, 10.0] + [curl, 0.0, curl, curl] * 4
    p = [0.25, -0.3, -0.35]
    pl = [-0.25, -0.3, -0.35]
    return {"type": "sample", "t": t,
            "glove_left": glove, "glove_right": glove,
            "controller_left": {"p": pl, "q": [0, 0, 0, 1]},
            "controller_right": {"p": p, "q": [0, 0, 0, 1]}}


async def main(url, mode, token):
    headers = {"Authorization": "Bearer " + token} if token else {}
    out = {"mode": mode, "answers": 0, "dropped": 0, "errors": [], "in_order": True}
    async with websockets.connect(url, extra_headers=headers, open_timeout=30, max_size=2**22) as ws:
        # Only the watchdog mode wants to hear the watchdog; the others give it a minute.
        watchdog_ms = 300 if mode == "watchdog" else 60000
        opening = {"type": "open", "robot": "r1pro_tesollo", "calibration": "quest_r1pro",
                   "watchdog_ms": watchdog_ms}
        if mode == "frames":
            opening["frames"] = {"every": 5, "cameras": ["ego"], "quality": 70}
        if mode == "repair":
            opening["repair"] = True
        await ws.send(json.dumps(opening))
        opened = json.loads(await asyncio.wait_for(ws.recv(), 60))
        out["opened"] = opened
        if opened.get("type") != "opened":
            print(json.dumps(out))
            return 1
        if mode == "session":
            for i in range(20):
                await ws.send(json.dumps(sample(0.01 * i, i)))
                m = json.loads(await asyncio.wait_for(ws.recv(), 30))
                if m.get("type") != "targets" or abs(m["t"] - 0.01 * i) > 1e-9:
                    out["in_order"] = False
                out["answers"] += 1
                out["last"] = m
            await ws.send("{not json")
            out["bad"] = json.loads(await asyncio.wait_for(ws.recv(), 30))
        elif mode == "repair":
            out["repairs"] = []
            for i in range(20):
                m_sample = sample(0.01 * i, i)
                fist = [10.0] + [90.0] * 19
                for k in range(0, 20, 4):
                    fist[k] = 0.0  # spreads at rest, flexes at 90
                m_sample["glove_left"] = m_sample["glove_right"] = fist
                await ws.send(json.dumps(m_sample))
                m = json.loads(await asyncio.wait_for(ws.recv(), 30))
                deepest = max([c["depth"] for c in m.get("collisions", [])], default=0.0)
                out["repairs"].append({"repair": m.get("repair"), "deepest": deepest})
                out["answers"] += 1
        elif mode == "frames":
            out["frames"] = []
            for i in range(20):
                await ws.send(json.dumps(sample(0.01 * i, i)))
                while True:  # a frame may come after its targets
                    m = json.loads(await asyncio.wait_for(ws.recv(), 60))
                    if m.get("type") == "targets":
                        out["answers"] += 1
                        break
                    if m.get("type") == "frame":
                        jpeg = base64.b64decode(m["jpeg"])
                        out["frames"].append({"t": m["t"], "camera": m["camera"], "width": m["width"],
                                              "height": m["height"], "soi": jpeg[:2].hex(), "eoi": jpeg[-2:].hex(),
                                              "bytes": len(jpeg)})
                    elif m.get("type") == "error":
                        out["errors"].append(m["error"])
            # The last frame may trail the last targets.
            try:
                while True:
                    m = json.loads(await asyncio.wait_for(ws.recv(), 3))
                    if m.get("type") == "frame":
                        out["frames"].append({"t": m["t"], "camera": m["camera"], "width": m["width"],
                                              "height": m["height"], "soi": base64.b64decode(m["jpeg"])[:2].hex(),
                                              "eoi": base64.b64decode(m["jpeg"])[-2:].hex(), "bytes": 0})
            except asyncio.TimeoutError:
                pass
        elif mode == "burst":
            n = 200
            for i in range(n):
                await ws.send(json.dumps(sample(0.01 * i, i)))
            last_t = -1
            while out["answers"] + out["dropped"] < n:
                m = json.loads(await asyncio.wait_for(ws.recv(), 30))
                if m.get("type") != "targets":
                    continue
                if m["t"] <= last_t:
                    out["in_order"] = False
                last_t = m["t"]
                out["answers"] += 1
                out["dropped"] += m["dropped"]
            out["last_t"] = last_t
        elif mode == "watchdog":
            for i in range(5):
                await ws.send(json.dumps(sample(0.01 * i, i, open_hand=True)))
                while True:  # a slow start may let the watchdog speak first
                    m = json.loads(await asyncio.wait_for(ws.recv(), 30))
                    if m.get("type") == "targets":
                        break
                out["before"] = m
                out["answers"] += 1
            while True:
                m = json.loads(await asyncio.wait_for(ws.recv(), 30))
                if m.get("type") == "watchdog":
                    break
            out["watchdog"] = m
            await ws.send(json.dumps(sample(1.0, 5)))
            while True:
                m = json.loads(await asyncio.wait_for(ws.recv(), 30))
                if m.get("type") == "targets":
                    out["after"] = m
                    break
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(asyncio.run(main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else "")))
