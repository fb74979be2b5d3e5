#!/usr/bin/env python3
"""The HTTP API fuzzed from its own OpenAPI description by schemathesis.

usage: schemathesis_check.py SCHEMATHESIS EGOTWIN OPENAPI_JSON [--examples 100] [--seed 1]

Starts `egotwin serve` with a token, one job worker and a data root of its
own (a short log in it, so that some generated jobs are real), then runs
`schemathesis run` over every operation of OPENAPI_JSON twice: with the
token and without it, with the checks not_a_server_error,
status_code_conformance, content_type_conformance and
response_schema_conformance. Passes when both runs find no failure and the
server is still up and answering afterwards. Exits 77 (skip) when
SCHEMATHESIS is not there (scripts/python-envs.sh makes it).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

CHECKS = "not_a_server_error,status_code_conformance,content_type_conformance,response_schema_conformance"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("schemathesis")
    ap.add_argument("egotwin")
    ap.add_argument("openapi")
    ap.add_argument("--log", help="a log copied into the data root as logs/short.jsonl")
    ap.add_argument("--examples", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    if not os.access(a.schemathesis, os.X_OK):
        print(f"schemathesis_check: {a.schemathesis} not found (scripts/python-envs.sh BUILD_DIR makes it): skipped")
        return 77

    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "data")
        os.makedirs(os.path.join(data, "logs"))
        if a.log:
            shutil.copy(a.log, os.path.join(data, "logs", "short.jsonl"))
        token = "schemathesis-token"
        token_file = os.path.join(tmp, "token")
        with open(token_file, "w") as f:
            f.write(token + "\n")
        server = subprocess.Popen(
            [a.egotwin, "serve", "--listen", "127.0.0.1:0", "--data-root", data, "--state-dir",
             os.path.join(tmp, "state"), "--workers", "1", "--token-file", token_file],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        failures = []
        try:
            m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", server.stdout.readline())
            if not m:
                print("schemathesis_check: no banner from egotwin serve", file=sys.stderr)
                return 1
            url = m.group(1)
            for label, headers in (("with the token", ["-H", f"Authorization: Bearer {token}"]),
                                   ("without the token", [])):
                start = time.monotonic()
                run = subprocess.run(
                    [a.schemathesis, "run", a.openapi, "--url", url, *headers, "--checks", CHECKS,
                     "--max-examples", str(a.examples), "--seed", str(a.seed), "--workers", "1",
                     "--request-timeout", "30"],
                    capture_output=True, text=True, timeout=1200, cwd=tmp)
                summary = [line for line in run.stdout.splitlines() if re.search(r"generated|passed|failures", line)]
                print(f"schemathesis {label}: exit {run.returncode} in {time.monotonic() - start:.0f} s; "
                      + " | ".join(s.strip() for s in summary[-2:]))
                if run.returncode != 0:
                    failures.append(f"schemathesis {label} exited {run.returncode}")
                    print(run.stdout[-6000:])
                    print(run.stderr[-2000:], file=sys.stderr)
                if server.poll() is not None:
                    failures.append(f"the server exited ({server.returncode}) during the run {label}")
                    break
            if server.poll() is None:
                with urllib.request.urlopen(url + "/healthz", timeout=5) as r:
                    if r.status != 200:
                        failures.append(f"/healthz after the runs: {r.status}")
        finally:
            server.terminate()
            try:
                out, _ = server.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                server.kill()
                out, _ = server.communicate()
            if failures:
                print("server output (tail):\n" + out[-3000:])
    for f in failures:
        print("schemathesis_check: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
