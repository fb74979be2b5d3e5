"""An export over a real Ray cluster on this machine equals the single export.

usage: ray_check.py PYTHON EGOTWIN_EXE LOGS_DIR

PYTHON is a venv's interpreter with the egotwin package and ray (the package
venv of scripts/python-envs.sh). The check starts a Ray head and two worker
nodes on loopback (`ray start`, a port and temporary folder of its own),
runs `python -m egotwin.ray export` over the bundled logs in 4 shards, kills
the Ray worker process of one shard mid-shard (SIGKILL, once that shard has
started writing), and compares the merged dataset with a single-process
`egotwin export` of the same manifest, file for file and byte for byte.
The launcher must say which shard it retried. Then `egotwin serve --backend
ray` on the same cluster takes an export job of the same logs, and its
dataset must equal the single export too. Exits 77 (ctest: skipped),
saying why, where that venv lacks ray or the package. Every wait is bounded.
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

EXPORT_OPTIONS = ["--robot", "r1pro_tesollo", "--duration", "3", "--fps", "10", "--cameras", "ego,right_wrist"]
TIMEOUT_S = 600


def files_under(root: Path):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def processes():
    """pid -> (ppid, argv) of every process."""
    out = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            argv = (d / "cmdline").read_bytes().split(b"\0")
            stat = (d / "stat").read_text()
            ppid = int(stat[stat.rindex(")") + 2:].split()[1])
        except (OSError, ValueError):
            continue
        out[int(d.name)] = (ppid, [a.decode(errors="replace") for a in argv if a])
    return out


def kill_one_shard_mid_way(dataset: Path, deadline: float):
    """SIGKILLs the Ray worker running a shard whose export has begun an
    episode and not finished; returns (shard, worker pid) or None."""
    shards = Path(str(dataset) + ".shards")
    while time.monotonic() < deadline:
        for pid, (ppid, argv) in processes().items():
            if len(argv) < 2 or not argv[0].endswith("egotwin") or argv[1] != "export" or "--shard" not in argv:
                continue
            shard = argv[argv.index("--shard") + 1]
            folder = Path(argv[argv.index("--out") + 1])
            if folder.parent != shards:
                continue
            begun = (folder / ".staging").is_dir() and any((folder / ".staging").iterdir())
            if begun and not (folder / "meta" / "egotwin_shard.json").exists():
                os.kill(ppid, signal.SIGKILL)
                return shard, ppid
        time.sleep(0.05)
    return None


def export_job_on_ray(exe: str, python: str, address: str, logs, tmp: Path, env) -> Path:
    """The same export as a server job, the server's backend Ray; returns the job's dataset folder."""
    state = tmp / "state"
    log = open(tmp / "serve.log", "w+")
    server = subprocess.Popen([exe, "serve", "--listen", "127.0.0.1:0", "--state-dir", str(state), "--data-root",
                               str(logs[0].parent), "--backend", "ray", "--ray-address", address, "--ray-python",
                               python, "--ray-shards", "2"], stdout=log, stderr=subprocess.STDOUT, env=env)
    try:
        url = None
        for _ in range(300):
            m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", (tmp / "serve.log").read_text())
            if m:
                url = m.group(1)
                break
            time.sleep(0.05)
        if not url:
            raise RuntimeError("egotwin serve did not start: " + (tmp / "serve.log").read_text())
        options = dict(zip(EXPORT_OPTIONS[::2], EXPORT_OPTIONS[1::2]))
        body = {"kind": "export", "logs": [p.name for p in logs], "robot": options.pop("--robot"),
                "options": {"duration": float(options["--duration"]), "fps": float(options["--fps"]),
                            "cameras": options["--cameras"]}}
        req = urllib.request.Request(url + "/v1/jobs", data=json.dumps(body).encode(), method="POST",
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=30) as r:
            job = json.loads(r.read())["id"]
        deadline = time.monotonic() + TIMEOUT_S
        view = {}
        while time.monotonic() < deadline:
            with urllib.request.urlopen(url + "/v1/jobs/" + job, timeout=30) as r:
                view = json.loads(r.read())
            if view.get("state") in ("done", "failed", "cancelled"):
                break
            time.sleep(0.2)
        if view.get("state") != "done":
            raise RuntimeError(f"the Ray export job ended {view.get('state')}: {view}")
        return state / "jobs" / job / "out"
    finally:
        server.terminate()
        server.wait(60)


def compare(name: str, got: Path, single: Path, failures, besides=()) -> None:
    """`besides`: files a job has of its own (its log.txt)."""
    if [f for f in files_under(got) if f not in besides] != files_under(single):
        failures.append(f"{name}: other files: {files_under(got)} against {files_under(single)}")
        return
    for f in files_under(single):
        if (got / f).read_bytes() != (single / f).read_bytes():
            failures.append(f"{name}: {f} differs from the single export's")


def main() -> int:
    python, exe, logs_dir = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    if not os.access(python, os.X_OK):
        print(f"skipped: no venv python at {python} (run scripts/python-envs.sh BUILD_DIR)")
        return 77
    probe = subprocess.run([python, "-c", "import egotwin.ray, ray"], capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"skipped: {python} cannot import egotwin.ray and ray:\n{probe.stderr[-2000:]}")
        return 77
    ray_cli = str(Path(python).parent / "ray")
    logs = sorted(Path(logs_dir).glob("*.jsonl"))
    if len(logs) < 4:
        print(f"FAIL: fewer than 4 bundled logs in {logs_dir}")
        return 1

    with tempfile.TemporaryDirectory(prefix="egotwin-ray-") as tmp:
        tmp = Path(tmp)
        manifest = tmp / "manifest.txt"
        manifest.write_text("".join(f"{p}\n" for p in logs))
        single = tmp / "single"
        r = subprocess.run([exe, "export", "--manifest", str(manifest), "--out", str(single), *EXPORT_OPTIONS],
                           capture_output=True, text=True, timeout=TIMEOUT_S)
        if r.returncode != 0:
            print(f"FAIL: the single export failed:\n{r.stdout}{r.stderr}")
            return 1

        port = 20000 + os.getpid() % 20000
        address = f"127.0.0.1:{port}"
        ray_tmp = tmp / "ray"  # short: Ray's socket paths must fit in 107 bytes
        # Hermetic: no token of an earlier Ray on this machine (~/.ray/auth_token) is asked for.
        env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0", RAY_AUTH_MODE="disabled", EGOTWIN_EXECUTABLE=exe)
        common = ["--node-ip-address=127.0.0.1", "--object-store-memory=100000000", "--disable-usage-stats"]
        started = []
        try:
            for argv in ([ray_cli, "start", "--head", f"--port={port}", "--num-cpus=0", "--include-dashboard=false",
                          f"--temp-dir={ray_tmp}", *common],
                         [ray_cli, "start", f"--address={address}", "--num-cpus=1", *common],
                         [ray_cli, "start", f"--address={address}", "--num-cpus=1", *common]):
                s = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=120)
                if s.returncode != 0:
                    print(f"FAIL: {' '.join(argv)}:\n{s.stdout[-2000:]}{s.stderr[-2000:]}")
                    return 1
                started.append(argv)
            dataset = tmp / "dataset"
            launcher = subprocess.Popen(
                [python, "-m", "egotwin.ray", "export", str(manifest), "--out", str(dataset), "--shards", "4",
                 "--address", address, "--num-cpus-per-task", "1", *EXPORT_OPTIONS],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
            killed = kill_one_shard_mid_way(dataset, time.monotonic() + TIMEOUT_S)
            try:
                output, _ = launcher.communicate(timeout=TIMEOUT_S)
            except subprocess.TimeoutExpired:
                launcher.kill()
                output, _ = launcher.communicate()
                print(f"FAIL: the launcher did not end within {TIMEOUT_S} s:\n{output[-4000:]}")
                return 1
            try:
                served = export_job_on_ray(exe, python, address, logs, tmp, env)
                served_error = None
            except (RuntimeError, OSError) as e:
                served, served_error = None, str(e)
        finally:
            subprocess.run([ray_cli, "stop", "--force"], capture_output=True, env=env, timeout=120)

        print(output[-4000:])
        failures = []
        if killed is None:
            failures.append("no shard was caught mid-way to kill")
        else:
            shard, pid = killed
            print(f"killed the Ray worker {pid} of shard {shard}")
            if f"shard {shard} retried" not in output:
                failures.append(f"the launcher did not say it retried shard {shard}")
        if launcher.returncode != 0:
            failures.append(f"the launcher exited with {launcher.returncode}")
        else:
            compare("python -m egotwin.ray", dataset, single, failures)
        if served_error:
            failures.append(f"serve --backend ray: {served_error}")
        else:
            compare("serve --backend ray", served, single, failures, besides=("log.txt",))
        if Path(str(dataset) + ".shards").exists():
            failures.append("the shards were left after the merge")
        for f in failures:
            print("FAIL:", f)
        if not failures:
            print(f"ok: 4 shards over Ray, one killed and retried, and a server's export job on Ray (2 shards), "
                  f"each equal to the single export ({len(files_under(single))} files)")
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
