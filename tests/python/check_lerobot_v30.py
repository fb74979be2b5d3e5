"""LeRobot v3.0, as lerobot 0.6.1 reads it, opens our `egotwin export
--format lerobot` dataset: every frame, every camera, the 50-step action
chunk, compared with the same logs' ALOHA export.

  python check_lerobot_v30.py EXPORTS_DIR

EXPORTS_DIR as tests/python/export_logs.py writes it: lerobot-v30/ (or,
before the v3.0 writer, only lerobot-v21/) and aloha/. Without lerobot-v30/
the v2.1 export is first converted by LeRobot's own converter
(lerobot.scripts.convert_dataset_v21_to_v30.convert_dataset, local root, no
push) in a copy beside it, lerobot-v21.v30/; the checks then run on the copy.

Runs in the lerobot venv (scripts/python-envs.sh); offline.
"""

import json
import os
import shutil
import sys
from pathlib import Path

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


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    exports = Path(sys.argv[1]).resolve()
    aloha_dir = exports / "aloha"
    root = exports / "lerobot-v30"
    if not root.exists():
        root = converted(exports / "lerobot-v21")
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
    lc.finish(failures, f"LeRobot {lerobot_version} on {root}")


if __name__ == "__main__":
    main()
