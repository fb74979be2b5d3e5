"""random_frame_decode_ms for `egotwin-bench export`: how long LeRobot's own
decoder (lerobot.datasets.video_utils.decode_video_frames, its default
backend) takes to fetch one frame at a random time of a dataset's video.

  python lerobot_decode.py DATASET VIDEO_KEY SAMPLES

Prints one JSON object. Each sample is one call, as LeRobotDataset makes it
per item and camera (opening the file, seeking, decoding up to the frame);
one untimed call first takes the imports' and the decoder's first-use cost.
Runs in the lerobot venv (scripts/python-envs.sh).
"""

import json
import random
import statistics
import sys
import time
from pathlib import Path

import lerobot
from lerobot.datasets.video_utils import decode_video_frames
from lerobot.utils.import_utils import get_safe_default_video_backend


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    root, key, samples = Path(sys.argv[1]), sys.argv[2], int(sys.argv[3])
    info = json.loads((root / "meta/info.json").read_text())
    fps = info["fps"]
    frames = info["total_frames"] // info["total_episodes"]
    videos = sorted(p for p in (root / "videos").rglob("*.mp4") if key in p.parts)
    if len(videos) != 1:
        sys.exit(f"{root}: expected one {key} video, found {len(videos)}")
    rng = random.Random(1)
    decode_video_frames(videos[0], [0.0], 1e-4)
    times_ms = []
    for _ in range(samples):
        t = rng.randrange(frames) / fps
        start = time.perf_counter()
        frame = decode_video_frames(videos[0], [t], 1e-4)
        times_ms.append((time.perf_counter() - start) * 1e3)
    print(json.dumps({
        "random_frame_decode_ms": statistics.mean(times_ms),
        "median_ms": statistics.median(times_ms),
        "max_ms": max(times_ms),
        "samples": samples,
        "frames_in_video": frames,
        "frame_shape": list(frame.shape),
        "backend": get_safe_default_video_backend(),
        "lerobot": lerobot.__version__,
        "codec": info["features"][key]["info"].get("video.codec"),
    }))


if __name__ == "__main__":
    main()
