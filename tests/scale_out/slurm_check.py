"""`egotwin slurm-script`, submitted to a real one-node Slurm, equals the single export.

usage: slurm_check.py EGOTWIN_EXE LOGS_DIR

Starts munged, slurmctld and slurmd (Debian's munge and slurm-wlm) on
loopback with a configuration, ports and state folder of its own; prints the
job-array script for the bundled logs in 3 shards, submits it with sbatch,
waits for the array and the merge job it submits, and compares the merged
dataset with a single-process export, file for file and byte for byte.
Exits 77 (ctest: skipped), saying why, where Slurm is not installed, this
is not root (the daemons run as root here) or slurmd cannot start on this
machine. Every wait is bounded.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

EXPORT_OPTIONS = ["--robot", "r1pro_tesollo", "--duration", "2", "--fps", "10", "--cameras", "ego"]
TIMEOUT_S = 600

SLURM_CONF = """ClusterName=egotwin-check
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={dir}/munge.socket
CredType=cred/munge
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/slurmctld.log
SlurmdLogFile={dir}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=localhost NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=1000 State=UNKNOWN
PartitionName=check Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""


def files_under(root: Path):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def tail(path: Path) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-15:])
    except OSError:
        return "(no log)"


def main() -> int:
    exe, logs_dir = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    missing = [t for t in ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol")
               if not shutil.which(t) and not Path(f"/usr/sbin/{t}").exists()]
    if missing:
        print(f"skipped: Slurm is not installed ({', '.join(missing)} missing; Debian: slurm-wlm and munge)")
        return 77
    if os.geteuid() != 0:
        print("skipped: the one-node Slurm here runs its daemons as root; run as root")
        return 77
    logs = sorted(Path(logs_dir).glob("*.jsonl"))
    sbin = lambda t: shutil.which(t) or f"/usr/sbin/{t}"  # noqa: E731

    with tempfile.TemporaryDirectory(prefix="egotwin-slurm-") as tmp:
        tmp = Path(tmp)
        d = tmp / "slurm"
        for sub in ("state", "spool"):
            (d / sub).mkdir(parents=True)
        key = d / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        base = 30000 + os.getpid() % 20000
        (d / "slurm.conf").write_text(SLURM_CONF.format(dir=d, ctld_port=base, d_port=base + 1,
                                                        cpus=max(1, os.cpu_count() or 1)))
        env = dict(os.environ, SLURM_CONF=str(d / "slurm.conf"))
        munged = [sbin("munged"), f"--socket={d}/munge.socket", f"--key-file={key}", f"--pid-file={d}/munged.pid",
                  f"--log-file={d}/munged.log", f"--seed-file={d}/munged.seed", "--force"]
        try:
            for argv in (munged, [sbin("slurmctld")], [sbin("slurmd"), "-N", "localhost"]):
                s = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=60)
                if s.returncode != 0:
                    print(f"skipped: {Path(argv[0]).name} cannot start on this machine ({s.returncode}): "
                          f"{(s.stdout + s.stderr).strip()[-1500:]}\n{tail(d / 'slurmd.log')}")
                    return 77
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                state = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=env).stdout
                if state.strip() in ("idle", "mixed", "allocated"):
                    break
                time.sleep(0.5)
            else:
                print(f"skipped: slurmd did not register with slurmctld within 60 s (node {state.strip()!r}):\n"
                      f"{tail(d / 'slurmd.log')}\n{tail(d / 'slurmctld.log')}")
                return 77

            work = tmp / "work"
            work.mkdir()
            (work / "manifest.txt").write_text("".join(f"{p}\n" for p in logs))
            single = work / "single"
            r = subprocess.run([exe, "export", "--manifest", "manifest.txt", "--out", str(single), *EXPORT_OPTIONS],
                               cwd=work, capture_output=True, text=True, timeout=TIMEOUT_S)
            if r.returncode != 0:
                print(f"FAIL: the single export failed:\n{r.stdout}{r.stderr}")
                return 1
            script = subprocess.run([exe, "slurm-script", "manifest.txt", "--out", "dataset", "--shards", "3",
                                     "--cpus-per-task", "1", "--", *EXPORT_OPTIONS],
                                    cwd=work, capture_output=True, text=True, env=env)
            if script.returncode != 0:
                print(f"FAIL: slurm-script failed: {script.stderr}")
                return 1
            (work / "export.sbatch").write_text(script.stdout)
            print(script.stdout)
            sub = subprocess.run(["sbatch", "--parsable", "export.sbatch"], cwd=work, capture_output=True, text=True,
                                 env=env, timeout=60)
            if sub.returncode != 0:
                print(f"FAIL: sbatch: {sub.stderr}")
                return 1
            print(f"submitted array job {sub.stdout.strip()}")
            dataset = work / "dataset"
            deadline = time.monotonic() + TIMEOUT_S
            # The first array task submits the merge before its export, so the
            # queue holds a job until the merge has run.
            while time.monotonic() < deadline:
                queue = subprocess.run(["squeue", "-h", "-o", "%i %j %T"], capture_output=True, text=True,
                                       env=env).stdout.strip()
                if not queue:
                    break
                time.sleep(1)
            else:
                print(f"FAIL: jobs still queued after {TIMEOUT_S} s:\n{queue}")
            outs = "\n".join(f"--- {p.name}\n{tail(p)}" for p in sorted(work.glob("egotwin-*.out")))
            print(outs)
        finally:
            subprocess.run(["scontrol", "shutdown"], capture_output=True, env=env, timeout=60)
            time.sleep(1)
            for pid_file in ("slurmd.pid", "slurmctld.pid", "munged.pid"):
                try:
                    os.kill(int((d / pid_file).read_text().strip()), 15)
                except (OSError, ValueError):
                    pass

        failures = []
        if not (dataset / "meta" / "info.json").exists():
            failures.append("no merged dataset")
        elif files_under(dataset) != files_under(single):
            failures.append(f"other files: {files_under(dataset)} against {files_under(single)}")
        else:
            for f in files_under(single):
                if (dataset / f).read_bytes() != (single / f).read_bytes():
                    failures.append(f"{f} differs from the single export's")
        if Path(str(dataset) + ".shards").exists():
            failures.append("the shards were left after the merge")
        for f in failures:
            print("FAIL:", f)
        if not failures:
            print(f"ok: a 3-task Slurm array and its merge job equal the single export "
                  f"({len(files_under(single))} files)")
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
