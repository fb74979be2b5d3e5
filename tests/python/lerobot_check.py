"""What the LeRobot checkers share: the ALOHA reference, the comparison of a
LeRobotDataset's items with it, and pyarrow's view of the Parquet files.

The reference values come from the same log exported as ALOHA HDF5 (raw
images, state, action, arm joints), read with h5py: a second writer and a
second reader, so nothing here reads our Parquet back through our own code.
Run by check_lerobot_v21.py and check_lerobot_v30.py inside a LeRobot venv
(scripts/python-envs.sh).
"""

import json
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

# openpi's action chunk: 50 steps from the frame on (openpi's
# src/openpi/training/data_loader.py asks LeRobot for
# {"action": [t / fps for t in range(action_horizon)]}).
ACTION_HORIZON = 50
# The width of one action token (retarget::kActionTokenWidth, docs/datasets.md).
TOKEN_WIDTH = 32

# Video against the raw ALOHA frames: H.264, yuv420p (chroma at half
# resolution), OpenCV's encoder defaults. Bounds set with a margin over what
# the first 2 s of every bundled log measured (docs/datasets.md), per camera
# frame on 0..255: the mean abs error and the share of channel values off by
# more than 64 (the thin, saturated skeleton lines and the robot's small
# bright details lose their chroma). The largest single difference is
# reported, not bounded: at half-resolution chroma one channel of a
# one-pixel detail may come back anywhere in 0..255. And each decoded frame
# must lie nearer to its own ALOHA frame than to the frames before and after it.
IMAGE_MEAN_ABS_MAX = 3.0
IMAGE_OFF_64_MAX = 0.002


class Failures:
    """Collects mismatches (all of them, not the first) and prints a summary."""

    def __init__(self):
        self.count = 0
        self.shown = 0

    def add(self, what):
        self.count += 1
        if self.shown < 40:
            print("MISMATCH", what)
            self.shown += 1

    def check(self, ok, what):
        if not ok:
            self.add(what)


def load_aloha(folder):
    """episode index -> dict of numpy arrays and attributes, from episode_N.hdf5."""
    episodes = {}
    for path in sorted(Path(folder).glob("episode_*.hdf5")):
        with h5py.File(path, "r") as f:
            ep = {
                "action": f["action"][()],
                "qpos": f["observations/qpos"][()],
                "arm_q": f["observations/arm_q"][()],
                "wrist_valid": f["observations/wrist_valid"][()],
                "subtask": [s.decode() if isinstance(s, bytes) else s for s in f["subtask"][()]],
                "images": {cam: f["observations/images"][cam][()] for cam in f["observations/images"]},
                "attrs": {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()},
            }
        episodes[int(ep["attrs"]["episode_index"])] = ep
    if not episodes:
        sys.exit(f"no episode_*.hdf5 in {folder}")
    return episodes


def interleave(action, hand_dim):
    """docs/datasets.md: two 32-wide tokens, left then right, each hand's part
    of `action` zero-padded (retarget::interleaveBimanual)."""
    tokens = np.zeros((2, TOKEN_WIDTH), dtype=np.float32)
    tokens[0, :hand_dim] = action[:hand_dim]
    tokens[1, :hand_dim] = action[hand_dim:2 * hand_dim]
    return tokens


def as_numpy(value):
    return value.numpy() if hasattr(value, "numpy") else np.asarray(value)


def as_uint8_hwc(image):
    """A LeRobot camera frame (C, H, W), float on [0, 1] or uint8, as (H, W, C) uint8."""
    a = as_numpy(image)
    if a.dtype != np.uint8:
        a = np.clip(np.rint(a * 255.0), 0, 255).astype(np.uint8)
    return np.transpose(a, (1, 2, 0))


class ImageErrors:
    """Per camera, the worst frame's mean abs error, share of values off by
    more than 64, and the largest single difference."""

    def __init__(self):
        self.worst = {}

    def check(self, cam, got, frames, k, where, failures):
        got = got.astype(np.int16)
        diff = np.abs(got - frames[k].astype(np.int16))
        mean, off, peak = float(diff.mean()), float(np.count_nonzero(diff > 64)) / diff.size, int(diff.max())
        w = self.worst.setdefault(cam, [0.0, 0.0, 0])
        self.worst[cam] = [max(w[0], mean), max(w[1], off), max(w[2], peak)]
        failures.check(mean <= IMAGE_MEAN_ABS_MAX and off <= IMAGE_OFF_64_MAX,
                       f"{where}: {cam} mean abs error {mean:.3f}, {off:.5f} off by > 64, largest {peak}")
        for j in (k - 1, k + 1):
            # Only where the neighbour itself differs from this frame by more
            # than twice the codec's error: a still scene's frames are alike.
            if 0 <= j < len(frames) and float(np.abs(frames[j].astype(np.int16) -
                                                       frames[k].astype(np.int16)).mean()) > 2 * mean:
                other = float(np.abs(got - frames[j].astype(np.int16)).mean())
                failures.check(mean < other, f"{where}: {cam} is nearer ALOHA frame {j} ({other:.3f}) "
                                             f"than its own ({mean:.3f})")

    def report(self):
        for cam in sorted(self.worst):
            mean, off, peak = self.worst[cam]
            print(f"images {cam}: worst frame mean abs error {mean:.3f} (bound {IMAGE_MEAN_ABS_MAX}), "
                  f"share off by > 64 {off:.5f} (bound {IMAGE_OFF_64_MAX}), "
                  f"largest difference {peak}")


def check_items(dataset, aloha, info, tolerance_s, failures):
    """Every item of the dataset against the ALOHA episodes: the values
    exactly, the action chunk and its padding, the images within the codec
    bounds, the timestamps within LeRobot's tolerance."""
    fps = info["fps"]
    features = info["features"]
    cams = [k for k, v in features.items() if v["dtype"] == "video"]
    hand_dim = features["action"]["shape"][0] // 2
    errors = ImageErrors()
    seen = 0
    start = time.monotonic()
    for i in range(len(dataset)):
        item = dataset[i]
        ep = int(item["episode_index"])
        k = int(item["frame_index"])
        where = f"item {i} (episode {ep}, frame {k})"
        if ep not in aloha:
            failures.add(f"{where}: no ALOHA episode {ep}")
            continue
        ref = aloha[ep]
        length = ref["action"].shape[0]
        failures.check(0 <= k < length, f"{where}: frame index past the ALOHA episode's {length} frames")
        if not 0 <= k < length:
            continue
        seen += 1
        t = float(item["timestamp"])
        failures.check(abs(t - k / fps) <= tolerance_s, f"{where}: timestamp {t} is not {k}/{fps}")
        for key, want in (("observation.state", ref["qpos"][k]), ("observation.arm_q", ref["arm_q"][k]),
                          ("observation.wrist_valid", np.float32(ref["wrist_valid"][k])),
                          ("action.interleaved", interleave(ref["action"][k], hand_dim))):
            got = as_numpy(item[key])
            # LeRobot hands a shape-[1] feature out as a scalar.
            if want.shape == () and got.shape == (1,):
                got = got.reshape(())
            failures.check(got.dtype == np.float32 and got.shape == want.shape and np.array_equal(got, want),
                           f"{where}: {key} {got.dtype}{got.shape} differs from the ALOHA file's")
        # The chunk: row j is frame k + j, clamped to the episode's last frame
        # and marked as padding past it.
        chunk = as_numpy(item["action"])
        rows = [min(k + j, length - 1) for j in range(ACTION_HORIZON)]
        failures.check(chunk.shape == (ACTION_HORIZON, 2 * hand_dim) and np.array_equal(chunk, ref["action"][rows]),
                       f"{where}: action chunk {chunk.shape} differs from ALOHA frames {rows[0]}..{rows[-1]}")
        pad = as_numpy(item["action_is_pad"])
        failures.check(np.array_equal(pad, np.array([k + j >= length for j in range(ACTION_HORIZON)])),
                       f"{where}: action_is_pad wrong")
        failures.check(item["subtask"] == ref["subtask"][k], f"{where}: subtask {item['subtask']!r}")
        failures.check(item["task"] == ref["attrs"]["task"], f"{where}: task {item['task']!r}")
        for cam in cams:
            name = cam.removeprefix("observation.images.")
            got = as_uint8_hwc(item[cam])
            want = ref["images"][name][k]
            if got.shape != want.shape:
                failures.add(f"{where}: {cam} is {got.shape}, the ALOHA frame {want.shape}")
                continue
            errors.check(cam, got, ref["images"][name], k, where, failures)
    expected = sum(ep["action"].shape[0] for ep in aloha.values())
    failures.check(seen == expected, f"LeRobot gave {seen} frames, the ALOHA files hold {expected}")
    print(f"{seen} frames ({len(cams)} cameras each) read through LeRobotDataset in "
          f"{time.monotonic() - start:.1f} s")
    errors.report()


def _arrow_value_type(dtype):
    return {"float32": pa.float32(), "float64": pa.float64(), "int64": pa.int64(), "int32": pa.int32(),
            "bool": pa.bool_(), "string": pa.string()}[dtype]


def _is_list(t):
    return pa.types.is_list(t) or pa.types.is_large_list(t) or pa.types.is_fixed_size_list(t)


def _check_column(path, name, column, feature, failures):
    """A column against its feature: scalars as the value type, [n] as lists of
    n, [a, b] as lists of a lists of b."""
    shape, want = feature["shape"], _arrow_value_type(feature["dtype"])
    where = f"{path}: column {name}"
    failures.check(column.null_count == 0, f"{where} has {column.null_count} nulls")
    t = column.type
    if isinstance(t, pa.ExtensionType):  # HF's Array2D: nested lists underneath
        t = t.storage_type
    if shape == [1] and not _is_list(t):
        ok = t == want or (want == pa.string() and pa.types.is_large_string(t))
        failures.check(ok, f"{where} is {t}, info.json declares {feature['dtype']}")
        return
    depth, inner = 0, t
    while _is_list(inner):
        inner, depth = inner.value_type, depth + 1
    failures.check(depth == len(shape) and inner == want,
                   f"{where} is {t}, info.json declares {feature['dtype']} {shape}")
    if depth != len(shape):
        return
    rows = column.to_pylist()
    bad = [r for r in rows if np.asarray(r).shape != tuple(shape)]
    failures.check(not bad, f"{where}: {len(bad)} rows not shaped {shape}")


def check_parquet(root, failures):
    """pyarrow reads every Parquet file under root; the data files have
    exactly the non-video features of info.json, with their types."""
    root = Path(root)
    info = json.loads((root / "meta/info.json").read_text())
    features = {k: v for k, v in info["features"].items() if v["dtype"] not in ("video", "image")}
    files = sorted(root.rglob("*.parquet"))
    failures.check(bool(files), f"{root}: no Parquet files")
    data_rows = 0
    for path in files:
        table = pq.read_table(path)
        if path.relative_to(root).parts[0] != "data":
            continue  # meta files (v3.0): read whole above; their columns are LeRobot's own
        data_rows += table.num_rows
        failures.check(set(table.column_names) == set(features),
                       f"{path}: columns {sorted(table.column_names)} are not the features {sorted(features)}")
        for name in table.column_names:
            if name in features:
                _check_column(path, name, table.column(name), features[name], failures)
    failures.check(data_rows == info["total_frames"],
                   f"{root}: {data_rows} data rows, info.json's total_frames {info['total_frames']}")
    print(f"pyarrow {pa.__version__} read {len(files)} Parquet files under {root} ({data_rows} data rows)")


def finish(failures, what):
    if failures.count:
        print(f"{what}: {failures.count} mismatched values")
        sys.exit(1)
    print(f"{what}: zero mismatched values")
