#!/usr/bin/env python3
"""`egotwin serve` under abuse, on loopback: slow clients must not starve it.

usage: abuse_check.py EGOTWIN DATA_ROOT LOG [--half-open 500] [--streams 100]
                      [--tries 100] [--json FILE]

Starts the server (no job workers, so submitted jobs stay queued; the
stream cap at --streams), then holds
  - --streams idle WebSocket streams (upgraded, nothing sent after), and
    checks that one more upgrade is refused with 503;
  - --half-open connections that sent part of a request line and wait; a
    keeper thread reopens each one the server drops (as a slow-loris
    client would), and records how long the server held it;
and meanwhile times --tries requests of each of GET /healthz and
POST /v1/jobs (each on a new connection). Passes when both have p99 within
200 ms, every answer is the expected one, and the server drops half-open
connections within its 2 s header timeout (plus 0.5 s of polling slack).
Prints one JSON object: the figures, the server's RSS before and after.
Loops are bounded in count and time; exits 1 on a failure, naming it.
"""
import argparse
import base64
import json
import os
import re
import resource
import select
import socket
import subprocess
import sys
import tempfile
import threading
import time

P99_LIMIT_S = 0.200
HEADER_TIMEOUT_S = 2.0
POLL_SLACK_S = 0.5


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def p99(xs):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(0.99 * len(xs)))]


def status_of(sock, timeout=5.0):
    """Reads a response head; returns its status code (-1: none)."""
    sock.settimeout(timeout)
    data = b""
    try:
        while b"\r\n\r\n" not in data and len(data) < 65536:
            chunk = sock.recv(4096)
            if not chunk:
                break
            data += chunk
    except OSError:
        return -1
    m = re.match(rb"HTTP/1\.[01] (\d{3})", data)
    return int(m.group(1)) if m else -1


def request(port, raw):
    """One request on a new connection; returns (status, seconds)."""
    start = time.monotonic()
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        s.sendall(raw)
        code = status_of(s)
    return code, time.monotonic() - start


def upgrade(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(("GET /v1/stream HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
    return s, status_of(s)


class HalfOpen(threading.Thread):
    """Holds `count` connections that sent a partial request line, reopening dropped ones."""

    PARTIAL = b"GET /v1/health HTT"

    def __init__(self, port, count):
        super().__init__(daemon=True)
        self.port, self.count = port, count
        self.socks = {}  # socket -> time it was opened
        self.held = []   # seconds the server held each dropped connection
        self.reopened = 0
        self.stop = threading.Event()
        self.started = time.monotonic()
        for _ in range(count):
            self.open()

    def open(self):
        s = socket.create_connection(("127.0.0.1", self.port), timeout=5)
        s.sendall(self.PARTIAL)
        s.setblocking(False)
        self.socks[s] = time.monotonic()

    def run(self):
        deadline = time.monotonic() + 300
        while not self.stop.is_set() and time.monotonic() < deadline:
            readable, _, _ = select.select(list(self.socks), [], [], 0.1)
            now = time.monotonic()
            for s in readable:
                try:
                    closed = s.recv(4096) == b""
                except (ConnectionResetError, BlockingIOError):
                    closed = True
                if closed:
                    self.held.append(now - self.socks.pop(s))
                    s.close()
                    self.open()
                    self.reopened += 1

    def close(self):
        self.stop.set()
        self.join(10)
        for s in self.socks:
            s.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("egotwin")
    ap.add_argument("data_root")
    ap.add_argument("log", help="a log under DATA_ROOT, relative to it (the submitted jobs')")
    ap.add_argument("--half-open", type=int, default=500)
    ap.add_argument("--streams", type=int, default=100)
    ap.add_argument("--tries", type=int, default=100)
    ap.add_argument("--json", help="also write the figures here")
    a = ap.parse_args()

    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    want = a.half_open + a.streams + 256
    if soft < want:
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, max(want, 4096)), hard))

    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        server = subprocess.Popen(
            [a.egotwin, "serve", "--listen", "127.0.0.1:0", "--data-root", a.data_root, "--state-dir",
             os.path.join(tmp, "state"), "--workers", "0", "--max-streams", str(a.streams)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            banner = server.stdout.readline()
            m = re.search(r"listening on http://127\.0\.0\.1:(\d+)", banner)
            if not m:
                print(f"abuse_check: no banner from egotwin serve: {banner!r}", file=sys.stderr)
                return 1
            port = int(m.group(1))
            time.sleep(0.2)
            rss_before = rss_mb(server.pid)

            streams = []
            for i in range(a.streams):
                s, code = upgrade(port)
                streams.append(s)
                if code != 101:
                    failures.append(f"stream {i + 1} of {a.streams}: status {code}, not 101")
                    break
            extra, refused = upgrade(port)
            extra.close()
            if refused != 503:
                failures.append(f"stream {a.streams + 1} (beyond the cap): status {refused}, not 503")

            keeper = HalfOpen(port, a.half_open)
            keeper.start()
            time.sleep(0.5)

            job = json.dumps({"kind": "replay", "log": a.log}).encode()
            probes, jobs = [], []
            for i in range(a.tries):
                code, t = request(port, b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
                probes.append(t)
                if code != 200:
                    failures.append(f"GET /healthz try {i + 1}: status {code}")
                code, t = request(port, b"POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
                                        b"application/json\r\nContent-Length: " + str(len(job)).encode() +
                                  b"\r\n\r\n" + job)
                jobs.append(t)
                if code != 201:
                    failures.append(f"POST /v1/jobs try {i + 1}: status {code}")
            # Long enough that every first-round half-open connection met its timeout.
            time.sleep(max(0.0, keeper.started + HEADER_TIMEOUT_S + POLL_SLACK_S + 0.2 - time.monotonic()))
            code, _ = request(port, b"GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
            if code != 200:
                failures.append(f"GET /v1/health after the load: status {code}")
            rss_after = rss_mb(server.pid)
            keeper.close()
            for s in streams:
                s.close()
            held = sorted(keeper.held)

            figures = {
                "half_open": a.half_open, "idle_streams": len(streams), "tries": a.tries,
                "stream_beyond_cap_status": refused,
                "healthz_p50_ms": sorted(probes)[len(probes) // 2] * 1e3, "healthz_p99_ms": p99(probes) * 1e3,
                "job_submit_p50_ms": sorted(jobs)[len(jobs) // 2] * 1e3, "job_submit_p99_ms": p99(jobs) * 1e3,
                "half_open_dropped": len(held), "half_open_reopened": keeper.reopened,
                "half_open_held_max_s": held[-1] if held else None,
                "rss_mb_before": rss_before, "rss_mb_after": rss_after,
            }
            if p99(probes) > P99_LIMIT_S:
                failures.append(f"GET /healthz p99 {p99(probes) * 1e3:.1f} ms over {P99_LIMIT_S * 1e3:.0f} ms")
            if p99(jobs) > P99_LIMIT_S:
                failures.append(f"POST /v1/jobs p99 {p99(jobs) * 1e3:.1f} ms over {P99_LIMIT_S * 1e3:.0f} ms")
            if len(held) < a.half_open:
                failures.append(f"only {len(held)} of {a.half_open} half-open connections were dropped")
            if held and held[-1] > HEADER_TIMEOUT_S + POLL_SLACK_S:
                failures.append(f"a half-open connection was held {held[-1]:.2f} s (header timeout "
                                f"{HEADER_TIMEOUT_S} s)")
            figures["failures"] = failures
            print(json.dumps(figures, indent=1))
            if a.json:
                with open(a.json, "w") as f:
                    json.dump(figures, f, indent=1)
        finally:
            server.terminate()
            try:
                server.wait(30)
            except subprocess.TimeoutExpired:
                server.kill()
    for f in failures:
        print("abuse_check: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
