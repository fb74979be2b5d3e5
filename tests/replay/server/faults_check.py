#!/usr/bin/env python3
"""`egotwin serve` under faults: each recovers with nothing lost or half-written.

usage: faults_check.py EGOTWIN LOG   (FAULTS_ONLY=kill-job,... runs only those)

LOG (a bundled log) is the data root's logs/take.jsonl. Each fault is run
against a fresh state folder and data root:

  kill-job      SIGKILL while a replay job runs; after a restart the server
                says it queued the job again, runs it, and its trajectory is
                the command line's replay of the same log, byte for byte.
  kill-upload   SIGKILL while a multipart upload is half sent; after a
                restart nothing of it is stored and no job is listed.
  kill-writes   SIGKILL while job submissions stream in; after a restart every
                state file parses, the jobs listed are exactly those files,
                and no temporary of an unfinished write is left.
  full-state    the state folder on a full file system: a submission gets 507
                naming the state folder and the reason, /readyz says why, and
                nothing half-written stays; the server keeps answering.
  full-dataset  an export job whose output fills the file system: the job
                fails saying why, leaves no partial dataset, and the server
                runs the next job.
  lost-root     the data root removed under a running server: /readyz says
                so, a submission is refused naming the log, the server stays up.

A full file system is a small tmpfs the test mounts (as root); where it may
not mount, RLIMIT_FSIZE stands in (a write past the limit fails with EFBIG),
and the check says which. Prints one line per fault; exits 1 on a failure.
"""
import json
import os
import re
import resource
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

FAILURES = []
SERVERS = []  # every server a fault started: stopped after it, whatever happened
MOUNTS = []   # every file system a fault mounted: unmounted after its servers stop


def check(ok, what):
    if not ok:
        FAILURES.append(what)
    return ok


class Server:
    def __init__(self, egotwin, state, data, workers=1, preexec=None):
        self.log = tempfile.NamedTemporaryFile("w+", suffix=".log", delete=False)
        self.proc = subprocess.Popen([egotwin, "serve", "--listen", "127.0.0.1:0", "--state-dir", state,
                                      "--data-root", data, "--workers", str(workers)],
                                     stdout=self.log, stderr=subprocess.STDOUT, preexec_fn=preexec)
        self.url = None
        for _ in range(300):
            m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", self.output())
            if m:
                self.url = m.group(1)
                break
            if self.proc.poll() is not None:
                break
            time.sleep(0.05)
        SERVERS.append(self)
        if not self.url:
            raise RuntimeError("egotwin serve did not start: " + self.output())

    def output(self):
        with open(self.log.name) as f:
            return f.read()

    def request(self, method, path, body=None, headers=None, timeout=30):
        req = urllib.request.Request(self.url + path, data=body, method=method, headers=headers or {})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def json(self, method, path, body=None):
        status, data = self.request(method, path, json.dumps(body).encode() if body is not None else None,
                                    {"Content-Type": "application/json"})
        try:
            return status, json.loads(data)
        except ValueError:
            return status, {"raw": data.decode(errors="replace")}

    def wait(self, job, states=("done", "failed", "cancelled"), seconds=180):
        deadline = time.monotonic() + seconds
        view = {}
        while time.monotonic() < deadline:
            _, view = self.json("GET", "/v1/jobs/" + job)
            if view.get("state") in states:
                return view
            time.sleep(0.05)
        return view

    def kill(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(30)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(60)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(30)
        if os.path.exists(self.log.name):
            os.unlink(self.log.name)


def partial_files(*roots):
    found = []
    for root in roots:
        for d, _, files in os.walk(root):
            found += [os.path.join(d, f) for f in files if ".part-" in f]
    return found


def kill_job(egotwin, tmp, log):
    state, data = os.path.join(tmp, "state"), os.path.join(tmp, "data")
    s = Server(egotwin, state, data)
    _, job = s.json("POST", "/v1/jobs", {"kind": "replay", "log": "logs/take.jsonl"})
    view = s.wait(job["id"], states=("running",), seconds=60)
    deadline = time.monotonic() + 60
    while view.get("state") == "running" and view.get("progress", 0) < 0.1 and time.monotonic() < deadline:
        _, view = s.json("GET", "/v1/jobs/" + job["id"])
    check(view.get("state") == "running", f"kill-job: the job was not running when killed ({view.get('state')})")
    progress = view.get("progress")
    s.kill()
    s.stop()
    s = Server(egotwin, state, data)
    said = re.search(r"from an earlier run: .*1 unfinished queued again", s.output())
    check(said, "kill-job: the restarted server did not say it queued the job again: " + s.output()[-300:])
    done = s.wait(job["id"])
    check(done.get("state") == "done", f"kill-job: after the restart the job is {done.get('state')}: {done}")
    _, served = s.request("GET", f"/v1/jobs/{job['id']}/artifacts/trajectory.csv")
    s.stop()
    cli = os.path.join(tmp, "cli")
    subprocess.run([egotwin, "replay", os.path.join(data, "logs/take.jsonl"), "--out", cli], check=True,
                   capture_output=True)
    with open(os.path.join(cli, "trajectory.csv"), "rb") as f:
        check(served == f.read(), "kill-job: the rerun's trajectory.csv differs from the command line's")
    return f"killed at progress {progress:.2f}; requeued, rerun, trajectory equal to the CLI's"


def kill_upload(egotwin, tmp, log):
    state, data = os.path.join(tmp, "state"), os.path.join(tmp, "data")
    s = Server(egotwin, state, data)
    with open(log, "rb") as f:
        content = f.read()
    boundary = "faultsboundary"
    body = (f"--{boundary}\r\nContent-Disposition: form-data; name=\"job\"\r\n\r\n{{\"kind\": \"replay\"}}\r\n"
            f"--{boundary}\r\nContent-Disposition: form-data; name=\"log\"; filename=\"take.jsonl\"\r\n\r\n"
            ).encode() + content + f"\r\n--{boundary}--\r\n".encode()
    port = int(s.url.rsplit(":", 1)[1])
    sock = socket.create_connection(("127.0.0.1", port))
    sock.sendall(f"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; boundary={boundary}\r\n"
                 f"Content-Length: {len(body)}\r\n\r\n".encode() + body[:len(body) // 2])
    time.sleep(0.3)
    s.kill()
    sock.close()
    s.stop()
    s = Server(egotwin, state, data)
    _, jobs = s.json("GET", "/v1/jobs")
    s.stop()
    stored = [os.path.join(d, f) for d, _, fs in os.walk(os.path.join(data, "uploads")) for f in fs]
    check(not stored, f"kill-upload: files of the half-sent upload were stored: {stored}")
    check(jobs.get("jobs") == [], f"kill-upload: jobs listed after the restart: {jobs}")
    return f"{len(body) // 2} of {len(body)} bytes sent; nothing stored, no job"


def kill_writes(egotwin, tmp, log):
    state, data = os.path.join(tmp, "state"), os.path.join(tmp, "data")
    s = Server(egotwin, state, data, workers=0)
    accepted = []
    stop = threading.Event()

    def submit():
        while not stop.is_set():
            try:
                status, job = s.json("POST", "/v1/jobs", {"kind": "audit", "log": "logs/take.jsonl"})
                if status == 201:
                    accepted.append(job["id"])
            except (OSError, urllib.error.URLError):
                return

    threads = [threading.Thread(target=submit) for _ in range(4)]
    for t in threads:
        t.start()
    time.sleep(1.0)
    s.kill()
    stop.set()
    for t in threads:
        t.join(30)
    s.stop()
    left_before = partial_files(state)
    # A write cut off in the middle, as a kill between write and rename leaves it
    # (the kill above rarely lands there): the restart must remove it.
    planted = os.path.join(state, "jobs", "0123456789abcdef.json.part-1-0")
    with open(planted, "w") as f:
        f.write('{"id": "0123456789abcdef", "sta')
    left_before.append(planted)
    s = Server(egotwin, state, data, workers=0)
    _, listed = s.json("GET", "/v1/jobs")
    said = s.output()
    s.stop()
    files = [f for f in os.listdir(os.path.join(state, "jobs")) if f.endswith(".json")]
    parsed = 0
    for f in files:
        try:
            with open(os.path.join(state, "jobs", f)) as fh:
                json.load(fh)
            parsed += 1
        except ValueError:
            pass
    ids = sorted(j["id"] for j in listed.get("jobs", []))
    check(parsed == len(files), f"kill-writes: {len(files) - parsed} state file(s) do not parse")
    check(ids == sorted(f[:-5] for f in files), "kill-writes: the jobs listed are not the state files")
    check(set(accepted) <= set(ids), f"kill-writes: {len(set(accepted) - set(ids))} accepted job(s) lost")
    check(not partial_files(state), "kill-writes: temporaries left after the restart")
    m = re.search(r"(\d+) partial file\(s\) of interrupted writes removed", said)
    check(m and int(m.group(1)) == len(left_before), "kill-writes: the restart did not say it removed the "
          f"{len(left_before)} interrupted write(s): {said[-300:]}")
    return (f"{len(accepted)} accepted before the kill, {len(ids)} listed after, all parse; "
            f"{len(left_before) - 1} temporaries left by the kill and 1 planted, removed and said")


def small_fs(path, kib):
    """Mounts a tmpfs of `kib` KiB at path; False where it may not."""
    os.makedirs(path, exist_ok=True)
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kib}k", "tmpfs", path],
                        capture_output=True).returncode == 0
    if ok:
        MOUNTS.append(path)
    return ok


def unmount(path):
    for server in SERVERS:  # a server still running keeps the file system busy
        server.stop()
    if subprocess.run(["umount", path], capture_output=True).returncode != 0:
        subprocess.run(["umount", "-l", path], capture_output=True)
    if path in MOUNTS:
        MOUNTS.remove(path)


def fsize_limit(kib):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (kib * 1024, kib * 1024))
    return apply


def full_state(egotwin, tmp, log):
    data = os.path.join(tmp, "data")
    mount = os.path.join(tmp, "small")
    if not small_fs(mount, 64):
        return "skipped: no tmpfs could be mounted (a per-file size limit cannot fill a folder of small files)"
    try:
        state = os.path.join(mount, "state")
        s = Server(egotwin, state, data, workers=0)
        codes, last = [], {}
        for _ in range(200):
            status, last = s.json("POST", "/v1/jobs", {"kind": "audit", "log": "logs/take.jsonl"})
            codes.append(status)
            if status != 201:
                break
        check(codes[-1] == 507, f"full-state: a submission to the full state folder got {codes[-1]}, not 507")
        check("state folder" in last.get("error", "") and "No space left" in last.get("error", ""),
              f"full-state: the 507 does not say why: {last}")
        status, ready = s.json("GET", "/readyz")
        check(status == 503, f"full-state: /readyz answered {status} on a full state folder")
        status, _ = s.json("GET", "/v1/health")
        check(status == 200, "full-state: /v1/health stopped answering")
        _, listed = s.json("GET", "/v1/jobs")
        s.stop()
        files = [f for f in os.listdir(os.path.join(state, "jobs")) if f.endswith(".json")]
        check(len(listed["jobs"]) == len(files) == codes.count(201), "full-state: jobs listed, files and 201s differ")
        check(not partial_files(state), "full-state: temporaries left")
        return f"{codes.count(201)} jobs taken, then 507: {last.get('error', '')[:90]}"
    finally:
        unmount(mount)


def full_dataset(egotwin, tmp, log):
    data = os.path.join(tmp, "data")
    mount = os.path.join(tmp, "small")
    how = "tmpfs of 2 MiB"
    preexec = None
    if small_fs(mount, 2048):
        state = os.path.join(mount, "state")
    else:
        how, state, preexec = "RLIMIT_FSIZE of 256 KiB (no tmpfs could be mounted)", os.path.join(tmp, "state"), \
            fsize_limit(256)
    try:
        s = Server(egotwin, state, data, workers=1, preexec=preexec)
        _, job = s.json("POST", "/v1/jobs", {"kind": "export", "log": "logs/take.jsonl",
                                             "options": {"format": "lerobot", "cameras": "ego", "duration": 10}})
        done = s.wait(job["id"])
        check(done.get("state") == "failed", f"full-dataset: the export is {done.get('state')}, not failed: {done}")
        error = done.get("error") or ""
        check(re.search(r"No space left|File too large", error), f"full-dataset: the failure does not say why: {error}")
        out = os.path.join(state, "jobs", job["id"], "out")
        left = sorted(os.listdir(out)) if os.path.isdir(out) else []
        check(left in ([], ["log.txt"]), f"full-dataset: the failed job left {left}")
        free = ""
        if preexec is None:  # the tmpfs: its space back once the partial dataset is gone
            st = os.statvfs(mount)
            share = st.f_bavail / st.f_blocks
            check(share > 0.8, f"full-dataset: only {share:.0%} of the file system is free after the failure")
            free = f", {share:.0%} free after"
        _, nxt = s.json("POST", "/v1/jobs", {"kind": "replay", "log": "logs/take.jsonl",
                                             "options": {"no_physics": True}})
        after = s.wait(nxt["id"]) if "id" in nxt else nxt
        check(after.get("state") == "done" or (after.get("state") == "failed" and after.get("error")),
              f"full-dataset: the next job did not run: {after}")
        s.stop()
        return (f"{how}: export failed ({error[-70:]}), left {left or 'nothing'}{free}; next job {after.get('state')}"
                f" {(after.get('error') or '')[-50:]}")
    finally:
        unmount(mount)


def lost_root(egotwin, tmp, log):
    state, data = os.path.join(tmp, "state"), os.path.join(tmp, "data")
    s = Server(egotwin, state, data)
    status, _ = s.json("GET", "/readyz")
    check(status == 200, f"lost-root: /readyz {status} before the data root went")
    shutil.rmtree(data)
    status, ready = s.json("GET", "/readyz")
    check(status == 503 and "data root" in ready.get("why", ""), f"lost-root: /readyz after: {status} {ready}")
    submitted, refused = s.json("POST", "/v1/jobs", {"kind": "replay", "log": "logs/take.jsonl"})
    check(400 <= submitted < 500 and "logs/take.jsonl" in refused.get("error", ""),
          f"lost-root: a submission got {submitted} {refused}")
    status, _ = s.json("GET", "/v1/health")
    check(status == 200, "lost-root: /v1/health stopped answering")
    s.stop()
    # As root, permissions do not stop reads: the folder is removed instead of made unreadable.
    how = "removed (permissions do not bind root)" if os.geteuid() == 0 else "removed"
    return f"{how}; /readyz 503 ({ready.get('why', '')[:70]}); submission {submitted}: {refused.get('error', '')[:50]}"


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    egotwin, log = sys.argv[1], sys.argv[2]
    only = os.environ.get("FAULTS_ONLY", "")
    for name, fault in (("kill-job", kill_job), ("kill-upload", kill_upload), ("kill-writes", kill_writes),
                        ("full-state", full_state), ("full-dataset", full_dataset), ("lost-root", lost_root)):
        if only and name not in only.split(","):
            continue
        with tempfile.TemporaryDirectory() as tmp:
            os.makedirs(os.path.join(tmp, "data", "logs"))
            shutil.copy(log, os.path.join(tmp, "data", "logs", "take.jsonl"))
            before = len(FAILURES)
            try:
                said = fault(egotwin, tmp, log)
            except Exception as e:  # a fault the check did not foresee is a failure too
                FAILURES.append(f"{name}: {type(e).__name__}: {e}")
                said = "error"
            finally:
                for server in SERVERS:
                    server.stop()
                SERVERS.clear()
                for path in list(MOUNTS):
                    unmount(path)
            print(f"faults_check: {name:13s} {'ok' if len(FAILURES) == before else 'FAILED'}: {said}", flush=True)
    for f in FAILURES:
        print("faults_check: " + f, file=sys.stderr)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
