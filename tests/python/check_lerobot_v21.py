"""LeRobot v2.1, as the lerobot that openpi reads it (0.3.x), opens our
`egotwin export --format lerobot-v2.1` dataset: every frame, every camera,
the 50-step action chunk, compared with the same logs' ALOHA export.

  python check_lerobot_v21.py EXPORTS_DIR

EXPORTS_DIR as tests/python/export_logs.py writes it: lerobot-v21/ and aloha/.

Runs in the lerobot-v21 venv (scripts/python-envs.sh); offline.
"""

import json
import os
import sys
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")

import lerobot_check as lc  # noqa: E402

try:  # 0.3.x moved the package out of lerobot.common; the older releases have it there
    from lerobot.datasets.lerobot_dataset import LeRobotDataset  # noqa: E402
except ImportError:
    from lerobot.common.datasets.lerobot_dataset import LeRobotDataset  # noqa: E402
from lerobot import __version__ as lerobot_version  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    exports = Path(sys.argv[1])
    root, aloha_dir = exports / "lerobot-v21", exports / "aloha"
    info = json.loads((root / "meta/info.json").read_text())
    if info.get("codebase_version") != "v2.1":
        sys.exit(f"{root}/meta/info.json: codebase_version {info.get('codebase_version')!r}, expected 'v2.1'")
    fps = info["fps"]
    dataset = LeRobotDataset("egotwin/check", root=root,
                             delta_timestamps={"action": [t / fps for t in range(lc.ACTION_HORIZON)]})
    print(f"lerobot {lerobot_version}: {dataset.num_episodes} episodes, {len(dataset)} frames, "
          f"video backend {dataset.video_backend}")
    failures = lc.Failures()
    failures.check(dataset.num_episodes == info["total_episodes"], "episode count differs from info.json")
    lc.check_items(dataset, lc.load_aloha(aloha_dir), info, dataset.tolerance_s, failures)
    lc.check_parquet(root, failures)
    lc.finish(failures, f"LeRobot {lerobot_version} on {root}")


if __name__ == "__main__":
    main()
