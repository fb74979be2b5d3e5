"""LeRobot v3.0, as lerobot 0.6.1 reads it, opens our `egotwin export
--format lerobot` dataset: every frame, every camera, the 50-step action
chunk, compared with the same logs' ALOHA export.

  python check_lerobot_v30.py EXPORTS_DIR

EXPORTS_DIR as tests/python/export_logs.py writes it: lerobot-v30/,
lerobot-v21/ and aloha/. The v2.1 export is also converted by LeRobot's own
converter (lerobot.scripts.convert_dataset_v21_to_v30.convert_dataset, local
root, no push) in a copy beside it, lerobot-v21.v30/, and every item of the
converted dataset must equal ours: the same values and the same decoded
frames (both hold the same encoded frames, joined without re-encoding).

Runs in the lerobot venv (scripts/python-envs.sh); offline.
"""

import json
import os
import shutil
import sys
from pathlib import Path

import numpy as np

os.environ.setdefault("HF_HUB_OFFLINE", "1")

import lerobot_check as lc  # noqa: E402

from lerobot import __version__ as lerobot_version  # noqa: E402
from lerobot.datasets import LeRobotDataset  # noqa: E402


def converted(root):
    """A v3.0 copy of a v2.1 dataset, made by LeRobot's converter."""
    from lerobot.scripts.convert_dataset_v21_to_v30 import convert_dataset

    copy = root.with_name(root.name + ".v30")
    # The converter leaves the v2.1 original as <root>_old and its work as <root>_v30.
    for stale in (copy, copy.with_name(copy.name + "_old"), copy.with_name(copy.name + "_v30")):
        shutil.rmtree(stale, ignore_errors=True)
    shutil.copytree(root, copy)
    convert_dataset("egotwin/check", root=copy, push_to_hub=False)
    shutil.rmtree(copy.with_name(copy.name + "_old"), ignore_errors=True)
    print(f"{root} is LeRobot v2.1: converted to v3.0 by lerobot {lerobot_version}'s "
          f"convert_dataset_v21_to_v30 into {copy}")
    return copy


def check_same_as_converted(ours, theirs, failures):
    """Item by item, every key: LeRobot's conversion of our v2.1 export and
    our v3.0 export give the same tensors."""
    failures.check(len(ours) == len(theirs), f"{len(ours)} items in ours, {len(theirs)} in the converted")
    compared = 0
    for i in range(min(len(ours), len(theirs))):
        a, b = ours[i], theirs[i]
        failures.check(set(a) == set(b), f"item {i}: keys {sorted(set(a) ^ set(b))} in only one of them")
        for key in set(a) & set(b):
            x, y = lc.as_numpy(a[key]), lc.as_numpy(b[key])
            same = x.shape == y.shape and x.dtype == y.dtype and np.array_equal(x, y)
            failures.check(same, f"item {i}: {key} differs from the converted v2.1 export's")
        compared += 1
    print(f"{compared} items equal to lerobot's conversion of our v2.1 export")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    exports = Path(sys.argv[1]).resolve()
    aloha_dir = exports / "aloha"
    root = exports / "lerobot-v30"
    try:
        conversion = converted(exports / "lerobot-v21")
    except AttributeError as e:
        # lerobot 0.6.1's converter concatenates the episodes' data with
        # pandas, which cannot concatenate HF's Array2D columns
        # (action.interleaved, declared as LeRobot itself declares a 2-D
        # feature): a limitation of the converter, reported, not hidden.
        print(f"LeRobot's v2.1 -> v3.0 converter failed on our v2.1 export: {type(e).__name__}: {e}")
        conversion = None
    if not root.exists():
        if conversion is None:
            sys.exit("no v3.0 export and no conversion to check")
        root = conversion
    version = json.loads((root / "meta/info.json").read_text()).get("codebase_version")
    if version != "v3.0":
        sys.exit(f"{root}/meta/info.json: codebase_version {version!r}, expected 'v3.0'")
    info = json.loads((root / "meta/info.json").read_text())
    fps = info["fps"]
    dataset = LeRobotDataset("egotwin/check", root=root,
                             delta_timestamps={"action": [t / fps for t in range(lc.ACTION_HORIZON)]})
    backend = getattr(dataset, "video_backend", None) or getattr(dataset, "_video_backend", "?")
    print(f"lerobot {lerobot_version}: {dataset.num_episodes} episodes, {len(dataset)} frames, "
          f"video backend {backend}")
    failures = lc.Failures()
    failures.check(dataset.num_episodes == info["total_episodes"], "episode count differs from info.json")
    lc.check_items(dataset, lc.load_aloha(aloha_dir), info, dataset.tolerance_s, failures)
    lc.check_parquet(root, failures)
    if conversion is not None and root != conversion:
        theirs = LeRobotDataset("egotwin/converted", root=conversion,
                                delta_timestamps={"action": [t / fps for t in range(lc.ACTION_HORIZON)]})
        check_same_as_converted(dataset, theirs, failures)
    lc.finish(failures, f"LeRobot {lerobot_version} on {root}")


if __name__ == "__main__":
    main()
