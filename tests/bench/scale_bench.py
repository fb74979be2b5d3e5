"""egotwin-bench scale: frames/s of an export sharded over a local Ray, for 1, 2 and 4 shards.

usage: scale_bench.py EGOTWIN_EXE LOGS_DIR [--quick]

Run in a venv with the egotwin package and ray (scripts/python-envs.sh's
package venv). One local Ray (``ray.init()``, every CPU of this machine);
the bundled logs' first seconds, all three cameras, exported by
``egotwin.ray.run_export`` with 1, 2 and 4 shards of one CPU each, and once
by a single ``egotwin export`` as the baseline. Prints one JSON object:
per shard count the wall time from submission to the merged dataset,
frames/s, the per-shard times and the merge's share; the per-shard figures
are what docs/scale-out.md projects a cluster from.
"""
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> int:
    exe, logs_dir = os.path.abspath(sys.argv[1]), sys.argv[2]
    quick = "--quick" in sys.argv[3:]
    import ray
    from egotwin import ray as egotwin_ray

    seconds = "2" if quick else "6"
    options = ["--robot", "r1pro_tesollo", "--duration", seconds, "--fps", "30"]
    logs = sorted(Path(logs_dir).glob("*.jsonl"))
    out = {"logs": len(logs), "seconds_per_log": float(seconds), "fps": 30,
           "cameras": "ego, left_wrist, right_wrist", "cpus": os.cpu_count()}
    with tempfile.TemporaryDirectory(prefix="egotwin-scale-") as tmp:
        tmp = Path(tmp)
        manifest = tmp / "manifest.txt"
        manifest.write_text("".join(f"{p.absolute()}\n" for p in logs))
        start = time.monotonic()
        r = subprocess.run([exe, "export", "--manifest", str(manifest), "--out", str(tmp / "single"), *options],
                           capture_output=True, text=True)
        single_s = time.monotonic() - start
        if r.returncode != 0:
            print(json.dumps({"error": "single export failed: " + r.stderr[-2000:]}))
            return 1
        frames = json.loads((tmp / "single" / "meta" / "info.json").read_text())["total_frames"]
        out["single"] = {"seconds": single_s, "frames": frames, "frames_per_s": frames / single_s}
        os.environ["EGOTWIN_EXECUTABLE"] = exe
        ray.init(log_to_driver=False, include_dashboard=False)
        out["ray_cpus"] = ray.cluster_resources().get("CPU", 0)
        out["shards"] = {}
        for n in (1, 2, 4):
            target = tmp / f"ray{n}"
            start = time.monotonic()
            summary = egotwin_ray.run_export(str(manifest), str(target), options, shards=n, num_cpus_per_task=1,
                                             log=lambda *_: None)
            wall = time.monotonic() - start
            shard_s = [s for _, s in summary["shard_seconds"]]
            out["shards"][str(n)] = {
                "seconds": wall, "frames": summary["frames"], "frames_per_s": summary["frames"] / wall,
                "shard_seconds": shard_s, "shard_seconds_total": sum(shard_s),
                "merge_seconds": summary["merge_seconds"], "speedup_vs_single": single_s / wall,
            }
        ray.shutdown()
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
