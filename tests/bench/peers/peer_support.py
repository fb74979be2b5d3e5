"""What the peer benchmarks share: calling the egotwin binaries, the compiled
robot as one URDF, the joint-target streams of the bundled logs, versions,
order statistics and the command line each module offers when run alone.

Nothing here is measured; it prepares the inputs every module measures on,
the same inputs egotwin's own benchmarks use.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import importlib.metadata
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator

# The robot the peers and egotwin-bench are compared on.
ROBOT = "r1pro_tesollo"


def version_of(distribution: str) -> str:
    """The installed version of a PyPI distribution (importlib.metadata)."""
    return importlib.metadata.version(distribution)


def egotwin_env(ctx: dict) -> dict:
    """The environment the egotwin binaries run in: the assets and vendor models of ctx."""
    env = dict(os.environ)
    env["EGOTWIN_ASSETS"] = str(ctx["assets"])
    # The render bench asks MuJoCo through this venv's python (render_peers.py --view).
    env.setdefault("EGOTWIN_PEERS_PYTHON", sys.executable)
    if ctx.get("vendor"):
        env["EGOTWIN_VENDOR_MODELS"] = str(ctx["vendor"])
    else:
        env.pop("EGOTWIN_VENDOR_MODELS", None)
    return env


def run_tool(args: list[str], env: dict | None = None, timeout: float = 900) -> str:
    """Runs a command under nice (the machine is shared) and returns its stdout; raises with its stderr."""
    done = subprocess.run(["nice", "-n", "5", *args], capture_output=True, text=True, env=env, timeout=timeout)
    if done.returncode != 0:
        tail = done.stderr.strip().splitlines()[-5:]
        raise RuntimeError(f"{' '.join(args[:3])}...: exit {done.returncode}: {' | '.join(tail)}")
    return done.stdout


def run_json(args: list[str], env: dict | None = None, timeout: float = 900) -> dict:
    """Runs a command that prints one JSON object and returns it."""
    return json.loads(run_tool(args, env, timeout))


def bench_json(ctx: dict, name: str, env: dict | None = None, timeout: float = 900) -> dict:
    """`egotwin-bench NAME --json`."""
    return run_json([str(ctx["bench"]), name, "--json"], env or egotwin_env(ctx), timeout)


@contextlib.contextmanager
def stdout_to_stderr() -> Iterator[None]:
    """Sends what C code prints on file descriptor 1 to stderr (pybullet prints
    its build time on import), so that stdout carries only the JSON."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


@dataclass
class Robot:
    """The compiled robot: its URDF file, the inspect report and the coordinates' groups."""

    urdf: Path
    report: dict
    self_contact_pairs: list[tuple[str, str]]
    groups: dict[str, list[str]] = field(default_factory=dict)  # group -> joint names
    hand_links: dict[str, set[str]] = field(default_factory=dict)  # hand group -> its links


def compiled_robot(ctx: dict, robot: str = ROBOT) -> Robot:
    """`egotwin inspect --robot ROBOT --write-urdf FILE --json`: the arm and the
    mounted hands as one URDF tree (same names) and the hand link pairs
    egotwin's Bullet world lets collide. Written once per scratch folder."""
    scratch = Path(ctx["scratch"])
    urdf = scratch / f"{robot}.urdf"
    cached = scratch / f"{robot}.inspect.json"
    if urdf.exists() and cached.exists():
        report = json.loads(cached.read_text())
    else:
        report = run_json([str(ctx["egotwin"]), "inspect", "--robot", robot, "--write-urdf", str(urdf), "--json"],
                          egotwin_env(ctx))
        cached.write_text(json.dumps(report))
    if "self_contact_pairs" not in report:
        raise RuntimeError("egotwin inspect --json gives no self_contact_pairs")
    pairs = [(a, b) for a, b in report["self_contact_pairs"]]
    groups, hands = coordinate_groups(ctx, robot, urdf)
    return Robot(urdf, report, pairs, groups, hands)


def coordinate_groups(ctx: dict, robot: str, urdf: Path) -> tuple[dict[str, list[str]], dict[str, set[str]]]:
    """Joint names per group, as egotwin-bench replay reports tracking: the
    arms from the robot config's groups, each hand = the moving joints under
    its mount (the config's mounts, each with its group); and each hand's
    links (the mount joint's child and every link below it)."""
    import yaml  # the peers' venv has PyYAML (a dependency of dex-retargeting)

    config = yaml.safe_load((Path(ctx["assets"]) / "robots" / f"{robot}.yaml").read_text())
    groups = {name: list(joints) for name, joints in config.get("groups", {}).items()}
    hands: dict[str, set[str]] = {}
    tree = urdf_tree(urdf)
    for mount in config.get("mounts", []):
        if mount["name"] not in tree.joint_child:
            raise RuntimeError(f"{urdf.name}: no mount joint {mount['name']}")
        root = tree.joint_child[mount["name"]]
        groups[mount["group"]] = tree.moving_joints_below(root)
        hands[mount["group"]] = tree.links_below(root)
    return groups, hands


@dataclass
class UrdfTree:
    """Links and joints of a URDF, enough to walk it."""

    joint_child: dict[str, str]
    joint_type: dict[str, str]
    child_joints: dict[str, list[str]]  # link -> joints hanging from it
    joint_order: list[str]

    def links_below(self, link: str) -> set[str]:
        """link and every link below it."""
        seen, stack = {link}, [link]
        while stack:
            for j in self.child_joints.get(stack.pop(), []):
                seen.add(self.joint_child[j])
                stack.append(self.joint_child[j])
        return seen

    def moving_joints_below(self, link: str) -> list[str]:
        """The non-fixed joints in the subtree of link, in file order."""
        below: set[str] = set()
        stack = [link]
        while stack:
            for j in self.child_joints.get(stack.pop(), []):
                below.add(j)
                stack.append(self.joint_child[j])
        return [j for j in self.joint_order if j in below and self.joint_type[j] != "fixed"]


def urdf_tree(urdf: Path) -> UrdfTree:
    """Parses the joints of a URDF file."""
    root = ET.parse(urdf).getroot()
    tree = UrdfTree({}, {}, {}, [])
    for j in root.findall("joint"):
        name = j.get("name")
        tree.joint_order.append(name)
        tree.joint_type[name] = j.get("type")
        tree.joint_child[name] = j.find("child").get("link")
        tree.child_joints.setdefault(j.find("parent").get("link"), []).append(name)
    return tree


@dataclass
class Trajectory:
    """A replay's joint targets (and egotwin's achieved values) at the control rate."""

    log: str
    rate_hz: float
    joints: list[str]      # coordinate order
    target: list[list[float]]    # per frame, per coordinate (rad or m)
    achieved: list[list[float]]  # egotwin's, for reference

    @property
    def seconds(self) -> float:
        return len(self.target) / self.rate_hz


def replay_targets(ctx: dict, log: Path, seconds: float, robot: str = ROBOT) -> Trajectory:
    """The joint targets egotwin's replay feeds its Bullet world for a log
    (`egotwin replay LOG --robot ROBOT --no-physics --out DIR`, DIR/trajectory.csv),
    the first `seconds` of them. The targets come from the hand maps and the
    arm IK and do not depend on the physics, so the kinematic replay gives the
    same stream egotwin-bench replay steps through."""
    out = Path(ctx["scratch"]) / f"replay_{log.stem}"
    if not (out / "trajectory.csv").exists():
        run_tool([str(ctx["egotwin"]), "replay", str(log), "--robot", robot, "--no-physics", "--out", str(out)],
                 egotwin_env(ctx))
    with open(out / "trajectory.csv", newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        joints = [h[: -len(".target")] for h in header if h.endswith(".target")]
        t_col = header.index("t")
        target_cols = [header.index(j + ".target") for j in joints]
        achieved_cols = [header.index(j + ".achieved") for j in joints]
        times, target, achieved = [], [], []
        for row in rows:
            times.append(float(row[t_col]))
            target.append([float(row[c]) for c in target_cols])
            achieved.append([float(row[c]) for c in achieved_cols])
    rate = (len(times) - 1) / (times[-1] - times[0]) if len(times) > 1 else 100.0
    rate = round(rate)  # the timeline's clock (100 Hz by default)
    keep = min(len(target), int(round(seconds * rate)))
    return Trajectory(log.stem, float(rate), joints, target[:keep], achieved[:keep])


def tracking(traj: Trajectory, achieved: list[list[float]], groups: dict[str, list[str]],
             names: tuple[str, ...] = ("left_arm", "right_arm", "left_hand", "right_hand")) -> dict:
    """Tracking error (achieved - target) per group, rms and max over frames and
    the group's coordinates (rad), as egotwin-bench replay reports it, plus
    `rms_rad` over all of those groups' coordinates together."""
    index = {j: i for i, j in enumerate(traj.joints)}
    out: dict = {}
    total_sq, total_n = 0.0, 0
    for g in names:
        cols = [index[j] for j in groups.get(g, []) if j in index]
        sq, mx, n = 0.0, 0.0, 0
        for tgt, ach in zip(traj.target, achieved):
            for c in cols:
                e = abs(ach[c] - tgt[c])
                sq += e * e
                mx = max(mx, e)
                n += 1
        out[g] = {"rms_rad": math.sqrt(sq / max(n, 1)), "max_rad": mx}
        total_sq += sq
        total_n += n
    out["rms_rad"] = math.sqrt(total_sq / max(total_n, 1))
    return out


def combined_rms(per_group: dict, groups: dict[str, list[str]],
                 names: tuple[str, ...] = ("left_arm", "right_arm", "left_hand", "right_hand")) -> float:
    """The rms over all coordinates of the named groups from per-group rms
    figures (each group weighted by its coordinate count; frames are common)."""
    sq = sum(per_group[g]["rms_rad"] ** 2 * len(groups[g]) for g in names)
    return math.sqrt(sq / sum(len(groups[g]) for g in names))


def median(values: list[float]) -> float:
    return statistics.median(values)


def ratio(ours: float | None, peer: float | None) -> float | None:
    """ours / peer, or None where either is missing or the peer is zero."""
    if ours is None or peer is None or peer == 0:
        return None
    return ours / peer


def default_ctx(args: argparse.Namespace) -> dict:
    """The ctx a module's run() takes, from the common command-line options."""
    scratch = args.scratch or tempfile.mkdtemp(prefix="egotwin-peers-")
    Path(scratch).mkdir(parents=True, exist_ok=True)
    return {"egotwin": args.egotwin, "bench": args.bench, "assets": args.assets,
            "vendor": args.vendor or None, "scratch": scratch, "quick": args.quick}


def add_common_options(parser: argparse.ArgumentParser) -> None:
    """--egotwin, --bench, --assets, --vendor, --scratch, --quick, --json."""
    parser.add_argument("--egotwin", required=True, help="path of the egotwin CLI")
    parser.add_argument("--bench", required=True, help="path of egotwin-bench")
    parser.add_argument("--assets", required=True, help="egotwin's assets folder")
    parser.add_argument("--vendor", default=os.environ.get("EGOTWIN_VENDOR_MODELS"),
                        help="vendor models folder (default: $EGOTWIN_VENDOR_MODELS)")
    parser.add_argument("--scratch", help="a folder to write in (default: a new temporary one)")
    parser.add_argument("--quick", action="store_true", help="a shorter run, for tests")
    parser.add_argument("--json", action="store_true", help="print one JSON object (compact)")


def standalone(run: Callable[[dict], dict], doc: str) -> None:
    """A module's main(): parses the common options, runs it, prints its JSON."""
    parser = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
    add_common_options(parser)
    args = parser.parse_args()
    result = run(default_ctx(args))
    print(json.dumps(result) if args.json else json.dumps(result, indent=2))
