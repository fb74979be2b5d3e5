"""egotwin-bench peers: the public peers from PyPI measured beside egotwin on
the same models and inputs, in one run, on this machine; one JSON object.

  python run_peers.py --egotwin BIN --bench BIN --assets DIR [--vendor DIR] [--quick] [--json]

Run by the peers' venv's python (make_venv.sh). Each part is a module here
with run(ctx) -> dict, measured in turn (never two at once, so they do not
share the cores): physics (PyBullet, MuJoCo: physics_peers.py), fk
(Pinocchio: kinematics_peers.py), collision (collision_peers.py), retarget
(retarget_peers.py), render (MuJoCo: render_peers.py). A part whose module is
missing is reported as skipped; a part that fails records its error and the
run goes on. `ours_ahead` answers the issue's two claims, ours ahead of every
peer on physics (realtime factor) and rendering (frames/s), from the ratios
ours / peer measured in this run: physics on each engine's slowest log
(`physics`) and log by log (`physics_per_log`, the worst log's ratio).
"""

from __future__ import annotations

import argparse
import importlib
import os
import platform
import sys
import time
import traceback
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # MuJoCo picks its GL backend on import
sys.dont_write_bytecode = True  # no __pycache__ in the source tree

sys.path.insert(0, str(Path(__file__).resolve().parent))

import peer_support as ps  # noqa: E402

# Output key -> module, in the order they run.
PARTS = (("physics", "physics_peers"), ("fk", "kinematics_peers"), ("collision", "collision_peers"),
         ("retarget", "retarget_peers"), ("render", "render_peers"))


def machine() -> dict:
    """What the figures were measured on."""
    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "load_average": list(os.getloadavg())}


def run_part(module_name: str, ctx: dict) -> dict:
    """One module's run(ctx), timed; a missing module is skipped, a failure recorded."""
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as e:
        if e.name == module_name:
            return {"skipped": f"{module_name}.py not present"}
        return {"error": f"importing {module_name}: {type(e).__name__}: {e}"}
    start = time.perf_counter()
    try:
        result = module.run(ctx)
    except Exception as e:
        tail = traceback.format_exc().strip().splitlines()[-3:]
        result = {"error": f"{type(e).__name__}: {e}", "where": tail}
    result["part_wall_s"] = time.perf_counter() - start
    return result


# The ratios ours / peer behind each claim: part -> name -> path in the part's "ratios".
CLAIMS = {
    "physics": {"figure": "realtime_factor (the minimum over the logs)",
                "peers": {"pybullet": ("pybullet", "realtime_factor"), "mujoco": ("mujoco", "realtime_factor"),
                          "mujoco_default_integrator": ("mujoco", "default_integrator", "realtime_factor")}},
    "physics_per_log": {"part": "physics", "figure": "realtime_factor, the worst of the per-log ratios",
                        "peers": {"pybullet": ("pybullet", "worst_log"), "mujoco": ("mujoco", "worst_log"),
                                  "mujoco_default_integrator": ("mujoco", "default_integrator", "worst_log")}},
    "render": {"figure": "fps (vendor R1 Pro from a camera in front of it, 640x480)",
               "peers": {"mujoco": ("fps",), "mujoco_rgb_only": ("fps_vs_rgb_only",)}},
}


def dig(tree: dict, path: tuple[str, ...]):
    """tree[path[0]][path[1]]..., or None where a step is missing."""
    for key in path:
        if not isinstance(tree, dict) or key not in tree:
            return None
        tree = tree[key]
    return tree


def ours_ahead(result: dict) -> dict:
    """The issue's claims, from this run's ratios: physics realtime factor and
    rendering frames/s, ours / each peer (> 1: ours ahead)."""
    out = {}
    for key, claim in CLAIMS.items():
        part = claim.get("part", key)
        ratios = {name: dig(result.get(part, {}), ("ratios", *path)) for name, path in claim["peers"].items()}
        ratios = {name: r for name, r in ratios.items() if isinstance(r, (int, float))}
        out[key] = {"figure": claim["figure"], "ours_over_peer": ratios,
                     "ahead_of_every_peer": bool(ratios) and all(r > 1 for r in ratios.values())}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ps.add_common_options(parser)
    parser.add_argument("--only", help="comma-separated parts to run (default: all)")
    args = parser.parse_args()
    ctx = ps.default_ctx(args)
    only = set(args.only.split(",")) if args.only else None
    result: dict = {"bench": "peers", "machine": machine(), "quick": bool(args.quick)}
    for key, module_name in PARTS:
        if only is None or key in only:
            print(f"egotwin-bench peers: {key}...", file=sys.stderr, flush=True)
            result[key] = run_part(module_name, ctx)
    result["ours_ahead"] = ours_ahead(result)
    import json

    print(json.dumps(result) if args.json else json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
