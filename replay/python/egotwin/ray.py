"""Exports sharded over a Ray cluster (docs/scale-out.md).

    python -m egotwin.ray export MANIFEST --out DATASET [--shards N]
        [--address auto] [--num-cpus-per-task 2] [--num-gpus-per-task 0]
        [--max-retries 3] [--keep-shards] [EXPORT OPTIONS...]

One Ray task per shard runs ``egotwin export --manifest MANIFEST --shard I/N``
into ``DATASET.shards/shard-0000I-of-0000N`` with the resources it asks for;
a task that fails or whose worker is killed is submitted again (its shard
resumes: whole episodes are kept), and the launcher says which shard was
retried and why. Once every shard is whole, ``egotwin merge`` joins them into
DATASET, the same bytes a single export writes. Options the launcher does not
know are passed to every ``egotwin export`` unchanged.

Without ``--address`` Ray starts on this machine (``ray.init()``); with one
it joins that cluster, unchanged otherwise. The manifest, its logs and the
dataset folder must be reachable at the same paths from every node (shared
storage); relative paths are read from the launcher's current folder.
"""
from __future__ import annotations

import argparse
import ctypes
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence

_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def find_executable() -> str:
    """The `egotwin` executable: $EGOTWIN_EXECUTABLE, the one beside this
    Python (a wheel installs it there), else the first on PATH."""
    explicit = os.environ.get("EGOTWIN_EXECUTABLE")
    if explicit:
        return explicit
    beside = Path(sys.executable).parent / "egotwin"
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    found = shutil.which("egotwin")
    if found:
        return found
    raise FileNotFoundError("no `egotwin` executable: install the egotwin wheel, put egotwin on PATH or set "
                            "EGOTWIN_EXECUTABLE")


def _die_with_parent() -> None:
    # The export ends when the Ray worker running it is killed, so that a
    # retried shard never meets a writer still running in its folder.
    ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)


def shard_folder(dataset: Path, index: int, count: int) -> Path:
    """Where shard `index` of `count` is written: beside the dataset."""
    return Path(str(dataset) + ".shards") / f"shard-{index:05d}-of-{count:05d}"


def manifest_logs(manifest: str) -> int:
    """Logs a manifest names (the same rules as `egotwin export --manifest`)."""
    n = 0
    with open(manifest, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                n += 1
    return n


def export_shard(executable: Optional[str], cwd: str, manifest: str, index: int, count: int, out: str,
                 options: Sequence[str]) -> Dict:
    """Runs one shard's export in this process's environment; raises
    RuntimeError with the export's last lines when it fails."""
    exe = executable or find_executable()
    env = dict(os.environ)
    try:  # a GPU Ray gave this task renders there (EGL device of that index)
        import ray
        gpus = ray.get_gpu_ids()
        if gpus and "EGOTWIN_EGL_DEVICE" not in env:
            env["EGOTWIN_EGL_DEVICE"] = str(int(gpus[0]))
    except Exception:  # not inside a Ray task
        pass
    command = [exe, "export", "--manifest", manifest, "--shard", f"{index}/{count}", "--out", out, *options]
    start = time.monotonic()
    proc = subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, preexec_fn=_die_with_parent)
    seconds = time.monotonic() - start
    if proc.returncode != 0:
        tail = "\n".join(proc.stdout.strip().splitlines()[-5:])
        raise RuntimeError(f"shard {index}/{count}: egotwin export exited with {proc.returncode}:\n{tail}")
    marker = json.loads((Path(cwd) / out / "meta" / "egotwin_shard.json").read_text())
    return {"shard": index, "seconds": seconds, "episodes": marker["episodes"], "frames": marker["frames"]}


def _largest_node(resource: str) -> float:
    import ray
    return max((n.get("Resources", {}).get(resource, 0.0) for n in ray.nodes() if n.get("Alive")), default=0.0)


def run_export(manifest: str, out: str, options: Sequence[str], shards: Optional[int] = None,
               address: Optional[str] = None, num_cpus_per_task: Optional[float] = None, num_gpus_per_task: float = 0,
               max_retries: int = 3, keep_shards: bool = False, executable: Optional[str] = None,
               log=print) -> Dict:
    """The launcher's work, for callers in Python; returns the merge's summary
    with the shards' figures. Raises RuntimeError when a shard fails more
    than `max_retries` times (the shards stay, and a rerun resumes them)."""
    import ray

    cwd = os.getcwd()
    dataset = Path(out).absolute()
    logs = manifest_logs(manifest)
    if logs == 0:
        raise ValueError(f"{manifest}: the manifest names no log")
    if address:
        ray.init(address=address, log_to_driver=False)
    elif not ray.is_initialized():
        ray.init(log_to_driver=False)
    # A task no node can hold would wait for ever: refused here instead.
    largest_cpus, largest_gpus = _largest_node("CPU"), _largest_node("GPU")
    if num_cpus_per_task is None:
        num_cpus_per_task = min(2.0, largest_cpus) or 1.0
    if num_cpus_per_task > largest_cpus:
        raise ValueError(f"--num-cpus-per-task {num_cpus_per_task:g}: no node of the cluster has that many CPUs "
                         f"(the largest has {largest_cpus:g})")
    if num_gpus_per_task > largest_gpus:
        raise ValueError(f"--num-gpus-per-task {num_gpus_per_task:g}: no node of the cluster has that many GPUs "
                         f"(the largest has {largest_gpus:g})")
    if shards is None:
        cpus = int(ray.cluster_resources().get("CPU", 1))
        shards = max(1, min(logs, cpus // max(1, int(num_cpus_per_task))))
    remote = ray.remote(export_shard).options(num_cpus=num_cpus_per_task, num_gpus=num_gpus_per_task,
                                              max_retries=0)
    log(f"egotwin.ray: {logs} logs in {shards} shards on {ray.cluster_resources().get('CPU', 0):g} CPUs, "
        f"{ray.cluster_resources().get('GPU', 0):g} GPUs")

    def submit(i: int):
        folder = shard_folder(dataset, i, shards)
        folder.parent.mkdir(parents=True, exist_ok=True)
        return remote.remote(executable, cwd, manifest, i, shards, str(folder), list(options))

    start = time.monotonic()
    pending = {submit(i): i for i in range(shards)}
    attempts = {i: 1 for i in range(shards)}
    done: List[Dict] = []
    retried: List[int] = []
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1)
        ref = ready[0]
        i = pending.pop(ref)
        try:
            result = ray.get(ref)
        except (ray.exceptions.RayError, RuntimeError) as e:
            reason = str(e).strip().splitlines()[-1] if str(e).strip() else type(e).__name__
            if attempts[i] > max_retries:
                raise RuntimeError(f"shard {i}/{shards} failed {attempts[i]} times, the last: {reason}; its folder "
                                   f"{shard_folder(dataset, i, shards)} is kept, and a rerun resumes it") from e
            attempts[i] += 1
            retried.append(i)
            log(f"egotwin.ray: shard {i}/{shards} retried (attempt {attempts[i]}): {type(e).__name__}: {reason}")
            pending[submit(i)] = i
            continue
        done.append(result)
        log(f"egotwin.ray: shard {i}/{shards} whole in {result['seconds']:.1f} s: {result['episodes']} episodes, "
            f"{result['frames']} frames ({len(done)}/{shards} shards)")

    exe = executable or find_executable()
    folders = [str(shard_folder(dataset, i, shards)) for i in range(shards)]
    merge_start = time.monotonic()
    merge = subprocess.run([exe, "merge", "--out", str(dataset), *folders], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    if merge.returncode != 0:
        raise RuntimeError(f"egotwin merge exited with {merge.returncode}: {merge.stdout.strip()}")
    merge_seconds = time.monotonic() - merge_start
    log("egotwin.ray: " + merge.stdout.strip())
    if not keep_shards:
        shutil.rmtree(Path(str(dataset) + ".shards"), ignore_errors=True)
    frames = sum(r["frames"] for r in done)
    seconds = time.monotonic() - start
    return {"shards": shards, "logs": logs, "episodes": sum(r["episodes"] for r in done), "frames": frames,
            "seconds": seconds, "frames_per_s": frames / seconds if seconds > 0 else 0.0, "merge_seconds": merge_seconds,
            "retried_shards": retried, "shard_seconds": sorted((r["shard"], r["seconds"]) for r in done)}


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m egotwin.ray",
        description="egotwin exports sharded over Ray: one task per shard, retried when it fails, then the merge. "
                    "Options not listed here go to every `egotwin export` (docs/scale-out.md).")
    sub = parser.add_subparsers(dest="command", required=True)
    ex = sub.add_parser("export", help="export the manifest's logs into one LeRobot v3.0 dataset",
                        description="Export the manifest's logs over Ray, one task per shard, then merge them into "
                                    "one LeRobot v3.0 dataset, the bytes a single `egotwin export` writes.",
                        epilog="Any other option (--robot, --fps, --cameras, --embodiment, --duration, ...) is "
                               "passed to every `egotwin export` unchanged.")
    ex.add_argument("manifest", help="the logs, one per line (as `egotwin export --manifest` takes them)")
    ex.add_argument("--out", required=True, help="the dataset folder; shards go beside it, in <out>.shards")
    ex.add_argument("--shards", type=int, help="shards (default: the cluster's CPUs over --num-cpus-per-task, "
                                               "at most one per log)")
    ex.add_argument("--address", help="a Ray cluster to join (auto: the one this machine is part of); "
                                      "default: start Ray here")
    ex.add_argument("--num-cpus-per-task", type=float,
                    help="CPUs a shard takes (default 2, or the largest node's CPUs where fewer)")
    ex.add_argument("--num-gpus-per-task", type=float, default=0,
                    help="GPUs a shard takes (default 0); it renders with EGL on the one Ray gives it")
    ex.add_argument("--max-retries", type=int, default=3, help="submissions again of a failed shard (default 3)")
    ex.add_argument("--keep-shards", action="store_true", help="keep <out>.shards after the merge")
    args, export_options = parser.parse_known_args(argv)
    for own in ("--shard", "--manifest"):
        if any(o == own or o.startswith(own + "=") for o in export_options):
            parser.error(f"{own} is the launcher's to set")
    if args.shards is not None and args.shards < 1:
        parser.error("--shards must be at least 1")
    try:
        summary = run_export(args.manifest, args.out, export_options, shards=args.shards, address=args.address,
                             num_cpus_per_task=args.num_cpus_per_task, num_gpus_per_task=args.num_gpus_per_task,
                             max_retries=args.max_retries, keep_shards=args.keep_shards)
    except (RuntimeError, ValueError, OSError) as e:
        print(f"egotwin.ray: {e}", file=sys.stderr)
        return 1
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
