"""LeRobot's own statistics on the inputs feature_stats_test.cc wrote, compared with ours.

Run by the test with a Python that has lerobot 0.6.1; --v21-python names a Python that has
lerobot 0.3.3 (the lerobot-v21 venv of scripts/python-envs.sh), which runs this script's
child for v2.1. Tolerance:
values LeRobot keeps as float32 within 2 float32 ulps of the larger magnitude; float64 ones
within 1e-12 relative; int64 ones and the JSON types (integer or float) exactly.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

F32_TOL = 2 * 2.0**-23
F64_TOL = 1e-12


def pixel_frames(k, w, h):
    x = np.arange(w, dtype=np.uint64)[None, :, None]
    y = np.arange(h, dtype=np.uint64)[:, None, None]
    c = np.arange(3, dtype=np.uint64)[None, None, :]
    hh = (np.uint64(k) * np.uint64(73856093)) ^ (x * np.uint64(19349663)) ^ (y * np.uint64(83492791)) ^ (
        c * np.uint64(2654435761))
    hh = (hh ^ (hh >> np.uint64(13))) * np.uint64(0x5BD1E995)
    v = (x.astype(np.int64) + 2 * y.astype(np.int64) + 40 * c.astype(np.int64) + k + ((hh >> np.uint64(7)) % np.uint64(64)).astype(np.int64)) % 256
    return v.astype(np.uint8)


def lerobot_stats(ours, workdir):
    """LeRobot's compute_episode_stats and aggregate_stats, serialized as LeRobot serializes them."""
    import lerobot
    from PIL import Image
    from lerobot.datasets.compute_stats import aggregate_stats, compute_episode_stats
    try:
        from lerobot.datasets.utils import serialize_dict
    except ImportError:
        from lerobot.datasets.io_utils import serialize_dict
    out = {"version": lerobot.__version__, "episodes": [], "images": []}
    per_episode = []
    for rec in ours["episodes"]:
        data, features = {}, {}
        for name, col in rec["inputs"].items():
            a = np.array(col["values"], dtype=col["dtype"])
            n = a.size // int(np.prod(col["shape"] or [1]))
            a = a.reshape([n] + (col["shape"] if col["shape"] else []))
            if col["shape"] == [1] and lerobot.__version__ >= "0.4":
                a = a.reshape(n)  # the 0.6.1 writer stores shape-(1,) features as (N,)
            data[name] = a
            features[name] = {"dtype": col["dtype"], "shape": col["shape"] or [1]}
        stats = compute_episode_stats(data, features)
        per_episode.append(stats)
        out["episodes"].append(serialize_dict(stats))
    for i, cam in enumerate(ours["images"]):
        paths = []
        for k in range(cam["length"]):
            p = os.path.join(workdir, f"cam{i}_frame{k}.png")
            if k in cam["sampled"]:  # LeRobot opens only the frames it samples
                Image.fromarray(pixel_frames(k, cam["width"], cam["height"])).save(p)
            paths.append(p)
        stats = compute_episode_stats({"observation.images.cam": paths},
                                      {"observation.images.cam": {"dtype": "video", "shape": [3, cam["height"], cam["width"]]}})
        out["images"].append(serialize_dict(stats["observation.images.cam"]))
    out["aggregate"] = serialize_dict(aggregate_stats(per_episode))
    fold = per_episode[0]
    for s in per_episode[1:]:
        fold = aggregate_stats([fold, s])
    out["fold"] = serialize_dict(fold)
    return out


def compare(ours, theirs, where, worst, problems):
    if isinstance(theirs, dict):
        keys = set(theirs) | set(ours)
        for k in sorted(keys):
            if k not in ours or k not in theirs:
                problems.append(f"{where}/{k}: only in {'ours' if k in ours else 'LeRobot'}")
                continue
            compare(ours[k], theirs[k], f"{where}/{k}", worst, problems)
        return
    a, b = np.array(ours, dtype=object), np.array(theirs, dtype=object)
    if a.shape != b.shape:
        problems.append(f"{where}: shape {a.shape} != LeRobot's {b.shape}")
        return
    for x, y in zip(a.ravel(), b.ravel()):
        if type(x) is not type(y):
            problems.append(f"{where}: {x!r} ({type(x).__name__}) vs LeRobot's {y!r} ({type(y).__name__})")
            return
        if isinstance(y, int):
            d, tol = abs(x - y), 0
        else:
            is32 = float(np.float32(y)) == y
            d = abs(x - y) / max(abs(y), 1e-30)
            tol = F32_TOL if is32 else F64_TOL
            if d > tol:
                d = abs(x - y) / max(abs(x), abs(y), 1.0)  # near zero: relative to 1
        worst["_compared"] = (worst.get("_compared", (0, ""))[0] + 1, "")
        stat = where.rsplit("/", 1)[-1]
        key = stat
        if d > worst.get(key, (0, ""))[0]:
            worst[key] = (d, f"{where}: ours {x!r}, LeRobot {y!r}")
        if d > tol:
            problems.append(f"{where}: ours {x!r}, LeRobot {y!r} (difference {d:.3g} > {tol:.3g})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ours", required=True)
    ap.add_argument("--report", required=True)
    ap.add_argument("--v21-python")
    ap.add_argument("--child", action="store_true")
    ap.add_argument("--version")
    args = ap.parse_args()
    ours = json.load(open(args.ours))
    if args.child:
        with tempfile.TemporaryDirectory() as d:
            json.dump(lerobot_stats(ours, d), sys.stdout)
        return 0
    report, failed = {}, False
    have_v21 = bool(args.v21_python) and os.path.exists(args.v21_python)
    runs = [("v30", sys.executable)] + ([("v21", args.v21_python)] if have_v21 else [])
    if not have_v21:
        report["v21"] = f"skipped: no Python with lerobot 0.3.3 ({args.v21_python or 'none given'})"
    for version, python in runs:
        run = subprocess.run([python, __file__, "--ours", args.ours, "--report", "-", "--child"],
                             env=dict(os.environ), capture_output=True, text=True)
        if run.returncode != 0:
            report[version] = {"error": run.stderr[-3000:]}
            failed = True
            continue
        theirs = json.loads(run.stdout)
        worst, problems = {}, []
        for e, (mine, ref) in enumerate(zip(ours["episodes"], theirs["episodes"])):
            compare(mine[version], ref, f"episode{e}", worst, problems)
        for i, (mine, ref) in enumerate(zip(ours["images"], theirs["images"])):
            compare(mine[version], ref, f"image{i}", worst, problems)
        compare(ours["aggregate"][version], theirs["aggregate"], "aggregate", worst, problems)
        compare(ours["fold"][version], theirs["fold"], "fold", worst, problems)
        report[version] = {"lerobot": theirs["version"], "problems": problems[:40], "problem_count": len(problems),
                           "values_compared": worst.pop("_compared", (0, ""))[0],
                           "largest_difference_per_stat": {k: v[1] + f" ({v[0]:.3g})" for k, v in sorted(worst.items())}}
        failed = failed or report[version]["values_compared"] == 0
        failed = failed or bool(problems)
    with open(args.report, "w") as f:
        json.dump(report, f, indent=1)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
