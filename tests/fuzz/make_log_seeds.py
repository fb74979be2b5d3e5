#!/usr/bin/env python3
"""Writes the fuzz_log and fuzz_egodex seeds: small files of each import
format, as docs/log-format.md describes them (column names as the importer
tests write them). The first byte of a fuzz_log seed picks its format, in
the order of kKinds in fuzz_log.cc.

usage: make_log_seeds.py ASSETS CORPUS_DIR   (CORPUS_DIR: tests/fuzz/corpus)
An EgoDex seed needs h5py; without it that seed is left out, saying so.
"""
import os
import sys

KIND = {"jsonl": 0, "native-csv": 1, "manus-csv": 2, "keypoints-csv": 3, "npy": 4, "npz": 5, "pose-csv": 6,
        "aria-mps": 7}


def write(path, kind, data):
    with open(path, "wb") as f:
        f.write(bytes([KIND[kind]]) + data)


def manus():
    angles = ["Thumb_CMC_Spread", "Thumb_CMC_Flex", "Thumb_PIP_Flex", "Thumb_DIP_Flex"]
    for finger in ("Index", "Middle", "Ring", "Pinky"):
        angles += [finger + j for j in ("_MCP_Spread", "_MCP_Flex", "_PIP_Flex", "_DIP_Flex")]
    head = ["Frame", "Elapsed_Time_In_Milliseconds", "Time"] + angles
    rows = [",".join(head)]
    for r in range(3):
        rows.append(",".join([str(1200 + r), f"{84210.5 + r * 16.667:.3f}", f"10:15:30:{123 + 17 * r}"] +
                             [f"{(s - 10) * 3.0 + 0.25 * r:g}" for s in range(20)]))
    return ("\n".join(rows) + "\n").encode()


def keypoints():
    head = ["t"] + [f"j{k}_{a}" for k in range(21) for a in "xyz"]
    rows = [",".join(head)]
    for r in range(3):
        rows.append(",".join([f"{r / 30:.4f}"] + [f"{0.01 * k + 0.001 * r:.4f}" if a != "z" else "0.4"
                                                    for k in range(21) for a in "xyz"]))
    return ("\n".join(rows) + "\n").encode()


def npy(rows=3):
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, 21, 3), }" % rows
    header += " " * (118 - len(header)) + "\n"
    import struct
    body = b"".join(struct.pack("<f", 0.01 * (i % 63)) for i in range(rows * 63))
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + body


def npz():
    import io
    import zipfile
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("keypoints_3d.npy", npy())
    return buf.getvalue()


def pose():
    head = ("t,headset_x,headset_y,headset_z,headset_qx,headset_qy,headset_qz,headset_qw,"
            "right_x,right_y,right_z,right_qx,right_qy,right_qz,right_qw")
    rows = [head] + [f"{r / 90:.4f},0,1.6,0,0,0,0,1,0.2,-0.3,-0.4,0,0,0,1" for r in range(3)]
    return ("\n".join(rows) + "\n").encode()


def aria():
    h = ["tracking_timestamp_us", "left_tracking_confidence"]
    for s in ("left", "right"):
        if s == "right":
            h.append("right_tracking_confidence")
        h += [f"{a}_{s}_landmark_{k}_device" for k in range(21) for a in ("tx", "ty", "tz")]
    for s in ("left", "right"):
        h += [f"{f}_{s}_device_wrist" for f in ("tx", "ty", "tz", "qx", "qy", "qz", "qw")]
    rows = [",".join(h)]
    for r in range(3):
        rows.append(",".join([str(1000 + 33333 * r)] + ["0.9" if "confidence" in c else
                                                        ("1" if c.startswith("qw") else "0.05") for c in h[1:]]))
    return ("\n".join(rows) + "\n").encode()


def main():
    assets, corpus = sys.argv[1], sys.argv[2]
    logs = os.path.join(corpus, "fuzz_log")
    os.makedirs(logs, exist_ok=True)
    for name in sorted(os.listdir(os.path.join(assets, "logs"))):
        if name.endswith(".jsonl"):
            with open(os.path.join(assets, "logs", name), "rb") as f:
                lines = f.read(4000).split(b"\n")[:-1]
            write(os.path.join(logs, name[:-6]), "jsonl", b"\n".join(lines) + b"\n")
    write(os.path.join(logs, "manus.csv"), "manus-csv", manus())
    write(os.path.join(logs, "keypoints.csv"), "keypoints-csv", keypoints())
    write(os.path.join(logs, "keypoints.npy"), "npy", npy())
    write(os.path.join(logs, "keypoints.npz"), "npz", npz())
    write(os.path.join(logs, "pose.csv"), "pose-csv", pose())
    write(os.path.join(logs, "aria.csv"), "aria-mps", aria())
    egodex = os.path.join(corpus, "fuzz_egodex")
    os.makedirs(egodex, exist_ok=True)
    try:
        import h5py
        import numpy as np
    except ImportError:
        print("make_log_seeds: no h5py: the EgoDex seed is left out")
        return 0
    joints = ["hip", "leftHand", "rightHand"] + [f"{s}{f}{j}" for s in ("left", "right")
                                                  for f in ("Thumb", "IndexFinger", "MiddleFinger", "RingFinger",
                                                            "LittleFinger")
                                                  for j in ("Knuckle", "IntermediateBase", "IntermediateTip", "Tip")]
    with h5py.File(os.path.join(egodex, "episode.hdf5"), "w") as f:
        n = 3
        f.create_dataset("transforms/camera", data=np.tile(np.eye(4, dtype=np.float32), (n, 1, 1)))
        for j in joints:
            m = np.tile(np.eye(4, dtype=np.float32), (n, 1, 1))
            m[:, :3, 3] = [0.1, -0.2, 0.4]
            f.create_dataset(f"transforms/{j}", data=m)
            f.create_dataset(f"confidences/{j}", data=np.full(n, 0.9, dtype=np.float32))
        f.attrs["llm_description"] = "a seed"
    return 0


if __name__ == "__main__":
    sys.exit(main())
