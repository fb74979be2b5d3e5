"""Collision peers: coal (the successor of FCL, through Pinocchio's geometry
model) and CoACD beside egotwin's self-collision audit, in one run.

What is measured:

- `collision.ours`, `collision.fcl`: `egotwin-bench audit --json` in the
  same run (ours: CollisionAudit::check at margin 0 with one CollisionCache
  over a 100 Hz bimanual stream; fcl: FCL 0.7 on the same pieces), and its
  vendor figures (DG-5F right hand, vendor meshes, random poses).
- `collision.coal`: coal 3 on the same robot and link pairs as egotwin's
  audit. The robot is egotwin's compiled r1pro_tesollo written as one URDF
  (`egotwin inspect --write-urdf`), loaded by Pinocchio (its URDF parser
  builds the coal shapes); the pairs are `audit_pairs` of
  `egotwin inspect --json`, every geometry pair of each audited link pair.
  A cylinder with a sphere of its radius on each end becomes one
  coal.Capsule, as egotwin's pieces (and the FCL reference) do. The
  poses: the joint targets of the bundled logs (`egotwin replay LOG
  --no-physics`, trajectory.csv: the hand-map targets and arm IK that
  `egotwin audit` checks). Per frame: every audited pair, collide() with
  contacts (coal's CollisionRequest, enable_contact, one contact: the
  penetration depth ours also gives), pair by pair
  (pinocchio.computeCollisions) and through coal's dynamic AABB tree
  broadphase (Pinocchio's BroadPhaseManager); `frames_per_s` is the faster.
  FK and geometry placement are timed apart (`placement_us_per_frame`) and
  left out of `frames_per_s`, as egotwin-bench leaves FK out of ours.
  Best of TIMING_RUNS passes (VENDOR_TIMING_RUNS on meshes), one core.
- agreement with ours: `egotwin audit LOG --mapping manus_dg5f_egopi`
  (frames.csv: the pairs in contact per frame). Jaccard over (frame, pair)
  items in contact for either; depth differences per frame where both find
  the same pairs (frames.csv carries the frame's largest depth).
- `_vendor`: the same on the vendor DG-5F collision meshes (egotwin's
  `--model-source vendor`: coal BVH meshes, OBBRSS, triangle tests; ours:
  convex pieces settled on the meshes' triangles), the right hand's own
  pairs (finger-finger, finger-palm), every VENDOR_STRIDE-th frame. coal's
  depth between two BVH meshes is that of a triangle pair, not the
  meshes': the depth differences there say little. Not in --quick (the
  vendor robot's cold decomposition takes a minute or more).
- `collision.coacd`, `collision.ours_decomposition`: the vendor DG-5F's
  right-hand collision meshes (each distinct mesh once; --quick: one)
  decomposed by CoACD (its defaults, seed 0) and by egotwin (its pieces
  read back from the decomposition cache `egotwin inspect --urdf
  dg5f_right.urdf` writes); pieces, time, and the stand-off of the pieces
  from the mesh measured by our own code for both (mesh_deviation.py:
  hull-surface samples to the mesh's solid). `worst_vendor_mesh`: the
  same on the vendor robot's mesh whose egotwin pieces stand off it the
  most by egotwin's own figure (the bench's max_deviation_mm).
"""

from __future__ import annotations

import csv
import hashlib
import os
import struct
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mesh_deviation as md  # noqa: E402
import peer_support as ps  # noqa: E402

LOGS = ("synthetic_hand_exercise", "synthetic_tomato_sorting", "synthetic_boxing", "synthetic_packaging")
MAPPING = "manus_dg5f_egopi"   # the DG-5F's default map: what replay and audit both use below
TIMING_RUNS = 3
VENDOR_TIMING_RUNS = 2         # the vendor meshes take about 10 ms a frame
VENDOR_STRIDE = 5              # every 5th frame (20 Hz) on the vendor meshes
CAPSULE_FIT_M = 1e-6           # a cylinder and two end spheres are one capsule within this
BROADPHASE_CHECK_STRIDE = 10  # frames on which the broadphase's contacts are checked against pair by pair
QUICK_SECONDS = 4.0
FULL_SECONDS = 60.0
HAND_PREFIX = "rl_dg_"         # the right DG-5F's links (vendor figures, decompositions)
QUICK_DECOMPOSITION_MESHES = ("rl_dg_1_tip_c",)
QUICK_COACD = {"mcts_iterations": 20, "mcts_nodes": 8, "mcts_max_depth": 2}  # --quick only: a shorter search


# --------------------------------------------------------------------------
# egotwin's side: the robot, its audit pairs, the audit's per-frame contacts
# --------------------------------------------------------------------------

def vendor_robot(ctx: dict) -> tuple[Path, dict]:
    """`egotwin inspect --model-source vendor --write-urdf --json`, with the
    decomposition cache in scratch (egotwin's pieces are read back from it);
    the seconds the cold build took are returned in the report."""
    scratch = Path(ctx["scratch"])
    urdf = scratch / "r1pro_tesollo.vendor.urdf"
    env = vendor_env(ctx)
    start = time.perf_counter()
    report = ps.run_json([str(ctx["egotwin"]), "inspect", "--robot", ps.ROBOT, "--model-source", "vendor",
                          "--write-urdf", str(urdf), "--json"], env)
    report["_inspect_s"] = time.perf_counter() - start
    return urdf, report


def vendor_env(ctx: dict) -> dict:
    """egotwin's environment for the vendor models: the vendor folder on the
    model path, the decomposition cache in scratch."""
    env = ps.egotwin_env(ctx)
    env["EGOTWIN_MODEL_PATH"] = str(ctx["vendor"])
    env["EGOTWIN_CACHE_DIR"] = str(Path(ctx["scratch"]) / "decomposition_cache")
    return env


def audit_pairs(report: dict, keep=lambda p: True) -> list[tuple[str, str, str]]:
    """(link a, link b, kind) of egotwin's collision audit."""
    if "audit_pairs" not in report:
        raise RuntimeError("egotwin inspect --json gives no audit_pairs")
    return [(p["a"], p["b"], p["kind"]) for p in report["audit_pairs"] if keep(p)]


def audit_frames(ctx: dict, log: Path, frames: int, source: str) -> list[dict]:
    """`egotwin audit LOG --mapping MAPPING`: per frame the pairs in contact
    (a set of sorted name pairs) and the largest depth (m)."""
    out = Path(ctx["scratch"]) / f"audit_{source}_{log.stem}"
    if not (out / "frames.csv").exists():
        args = [str(ctx["egotwin"]), "audit", str(log), "--robot", ps.ROBOT, "--mapping", MAPPING,
                "--out", str(out)]
        env = ps.egotwin_env(ctx)
        if source == "vendor":
            args += ["--model-source", "vendor"]
            env = vendor_env(ctx)
        ps.run_tool(args, env)
    rows = []
    with open(out / "frames.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["mapping"] != MAPPING:
                continue
            pairs = {tuple(sorted(p.split("/"))) for p in row["pairs"].split(";") if p}
            rows.append({"pairs": pairs, "max_depth": float(row["max_depth_m"] or 0)})
            if len(rows) == frames:
                break
    return rows


# --------------------------------------------------------------------------
# coal through Pinocchio
# --------------------------------------------------------------------------

class CoalAudit:
    """coal on egotwin's audited link pairs of one URDF: one geometry object
    per piece, every piece pair of every audited link pair."""

    def __init__(self, urdf: Path, pairs: list[tuple[str, str, str]], package_dirs: list[str] | None = None):
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(urdf))
        full = pin.buildGeomFromUrdf(self.model, str(urdf), pin.GeometryType.COLLISION, None, package_dirs or [])
        links = {a for a, _, _ in pairs} | {b for _, b, _ in pairs}
        self.geom = self._pieces(full, links)
        self.link_of = [self.model.frames[g.parentFrame].name for g in self.geom.geometryObjects]
        by_link: dict[str, list[int]] = {}
        for i, link in enumerate(self.link_of):
            by_link.setdefault(link, []).append(i)
        self.pair_of: list[tuple[str, str]] = []
        for a, b, _ in pairs:
            for ga in by_link.get(a, []):
                for gb in by_link.get(b, []):
                    self.geom.addCollisionPair(pin.CollisionPair(ga, gb))
                    self.pair_of.append(tuple(sorted((a, b))))
        self.link_pairs = len(pairs)
        self.pair_set = {tuple(sorted((a, b))) for a, b, _ in pairs}
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(self.geom)
        for req in self.gdata.collisionRequests:
            req.enable_contact = True
            req.num_max_contacts = 1
            req.security_margin = 0.0
        self.broadphase = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(self.model, self.geom, self.gdata)

    def _pieces(self, full, links: set[str]):
        """The geometry of the audited links, capsules merged (cylinder plus
        a sphere of its radius on each end)."""
        import coal

        pin = self.pin
        out = pin.GeometryModel()
        objs = [g for g in full.geometryObjects if self.model.frames[g.parentFrame].name in links]
        used = [False] * len(objs)
        for i, g in enumerate(objs):
            if not isinstance(g.geometry, coal.Cylinder):
                continue
            r, hl = g.geometry.radius, g.geometry.halfLength
            axis, mid = g.placement.rotation[:, 2], g.placement.translation
            ends = []
            for end in (-hl, hl):
                for j, s in enumerate(objs):
                    if used[j] or j == i or j in ends or s.parentFrame != g.parentFrame:
                        continue
                    if not isinstance(s.geometry, coal.Sphere) or abs(s.geometry.radius - r) > 1e-9 * r:
                        continue
                    c = s.placement.translation - mid
                    along = float(c @ axis)
                    if np.linalg.norm(c - along * axis) <= 1e-7 and (along - end) ** 2 / (2 * r) <= CAPSULE_FIT_M:
                        ends.append(j)
                        break
            if len(ends) != 2:
                continue
            a0 = float((objs[ends[0]].placement.translation - mid) @ axis)
            a1 = float((objs[ends[1]].placement.translation - mid) @ axis)
            used[i] = used[ends[0]] = used[ends[1]] = True
            placement = pin.SE3(g.placement.rotation, mid + axis * (a0 + a1) / 2)
            out.addGeometryObject(pin.GeometryObject(g.name + "_capsule", g.parentJoint, g.parentFrame, placement,
                                                     coal.Capsule(r, abs(a1 - a0))))
        for j, g in enumerate(objs):
            if not used[j]:
                out.addGeometryObject(pin.GeometryObject(g))
        return out

    def pieces_by_kind(self) -> dict[str, int]:
        kinds: dict[str, int] = {}
        for g in self.geom.geometryObjects:
            name = type(g.geometry).__name__
            kinds[name] = kinds.get(name, 0) + 1
        return kinds

    def configurations(self, joints: list[str], frames: list[list[float]]) -> list[np.ndarray]:
        """Pinocchio configurations from egotwin's coordinate rows (a continuous
        joint's angle as its cos and sin)."""
        index = {j: i for i, j in enumerate(joints)}
        cols = []
        for jid in range(1, self.model.njoints):
            name = self.model.names[jid]
            if name in index:
                cols.append((index[name], self.model.joints[jid].idx_q, self.model.joints[jid].nq))
        rows = np.asarray(frames, np.float64)
        out = []
        for row in rows:
            q = self.pin.neutral(self.model)
            for c, iq, nq in cols:
                if nq == 1:
                    q[iq] = row[c]
                else:
                    q[iq], q[iq + 1] = np.cos(row[c]), np.sin(row[c])
            out.append(q)
        return out

    def contacts(self, q: np.ndarray) -> dict[tuple[str, str], float]:
        """The audited link pairs in contact at q and their depths (m, > 0)."""
        pin = self.pin
        found: dict[tuple[str, str], float] = {}
        if not pin.computeCollisions(self.model, self.data, self.geom, self.gdata, q, False):
            return found
        for k, result in enumerate(self.gdata.collisionResults):
            if result.isCollision():
                depth = -result.getContact(0).penetration_depth
                key = self.pair_of[k]
                found[key] = max(found.get(key, 0.0), depth)
        return found

    def broadphase_agrees(self, q: np.ndarray) -> bool:
        """Whether the broadphase pass finds the same colliding geometry pairs
        as the pair-by-pair pass at q (results cleared in between)."""
        pin = self.pin
        found = []
        for broad in (True, False):
            for result in self.gdata.collisionResults:
                result.clear()
            if broad:
                callback = pin.CollisionCallBackDefault(self.geom, self.gdata, False)
                pin.computeCollisions(self.model, self.data, self.broadphase, callback, q)
            else:
                pin.computeCollisions(self.model, self.data, self.geom, self.gdata, q, False)
            found.append({k for k, r in enumerate(self.gdata.collisionResults) if r.isCollision()})
        return found[0] == found[1]

    def time_pairwise(self, qs: list[np.ndarray]) -> float:
        """Seconds for FK, placements and every pair's collide() over qs."""
        pin, m, d, g, gd = self.pin, self.model, self.data, self.geom, self.gdata
        start = time.perf_counter()
        for q in qs:
            pin.computeCollisions(m, d, g, gd, q, False)
        return time.perf_counter() - start

    def time_broadphase(self, qs: list[np.ndarray]) -> float:
        """The same through the dynamic AABB tree."""
        pin, m, d, mgr = self.pin, self.model, self.data, self.broadphase
        callback = pin.CollisionCallBackDefault(self.geom, self.gdata, False)
        start = time.perf_counter()
        for q in qs:
            pin.computeCollisions(m, d, mgr, callback, q)
        return time.perf_counter() - start

    def time_placements(self, qs: list[np.ndarray]) -> float:
        """Seconds for FK and geometry placements alone over qs."""
        pin, m, d, g, gd = self.pin, self.model, self.data, self.geom, self.gdata
        start = time.perf_counter()
        for q in qs:
            pin.updateGeometryPlacements(m, d, g, gd, q)
        return time.perf_counter() - start


def coal_timing(coal_audit: CoalAudit, qs: list[np.ndarray], runs: int) -> dict:
    """Frames per second, best of `runs`, FK and placement left out."""
    pair, broad, place = 1e18, 1e18, 1e18
    for _ in range(runs):
        place = min(place, coal_audit.time_placements(qs))
        pair = min(pair, coal_audit.time_pairwise(qs))
        broad = min(broad, coal_audit.time_broadphase(qs))
    n = len(qs)
    pair_q, broad_q = max(pair - place, 1e-12), max(broad - place, 1e-12)
    best = min(pair_q, broad_q)
    return {"frames_per_s": n / best, "us_per_frame": best * 1e6 / n,
            "pairwise_frames_per_s": n / pair_q, "broadphase_frames_per_s": n / broad_q,
            "with_fk_frames_per_s": n / min(pair, broad), "placement_us_per_frame": place * 1e6 / n,
            "frames": n}


def agreement(ours: list[dict], theirs: list[dict[tuple[str, str], float]]) -> dict:
    """Jaccard of the (frame, pair) items in contact, the frames that differ,
    and depth differences where both find the same pairs."""
    both = either = frames_differ = only_ours = only_theirs = 0
    depth_diff = []
    for o, t in zip(ours, theirs):
        a, b = o["pairs"], set(t)
        both += len(a & b)
        either += len(a | b)
        only_ours += len(a - b)
        only_theirs += len(b - a)
        if a != b:
            frames_differ += 1
        elif a and o["max_depth"] is not None:
            depth_diff.append(abs(o["max_depth"] - max(t.values())))
    depth_diff.sort()
    q = (lambda p: depth_diff[min(len(depth_diff) - 1, int(p * len(depth_diff)))] * 1e3) if depth_diff else (
        lambda p: None)
    return {"jaccard": both / either if either else 1.0, "pair_frames_both": both,
            "pair_frames_ours_only": only_ours, "pair_frames_peer_only": only_theirs,
            "frames_differing": frames_differ, "frames": len(ours),
            "median_depth_difference_mm": q(0.5), "p99_depth_difference_mm": q(0.99)}


def restrict(frame: dict, pairs: set[tuple[str, str]]) -> dict:
    """An audit frame's contacts among the given pairs; its largest depth only
    where it had no contact outside them (frames.csv gives one per frame)."""
    inside = frame["pairs"] & pairs
    return {"pairs": inside, "max_depth": frame["max_depth"] if inside == frame["pairs"] else None}


def coal_on_logs(ctx: dict, coal_audit: CoalAudit, source: str, stride: int, seconds: float) -> dict:
    """coal's timing and its agreement with egotwin's audit over the bundled logs."""
    assets = Path(ctx["assets"])
    logs = LOGS[:1] if ctx["quick"] else LOGS
    qs_all, ours_all, theirs_all, per_log = [], [], [], {}
    for name in logs:
        log = assets / "logs" / f"{name}.jsonl"
        traj = ps.replay_targets(ctx, log, seconds)
        ours = audit_frames(ctx, log, len(traj.target), source)
        if len(ours) != len(traj.target):
            raise RuntimeError(f"{name}: audit has {len(ours)} frames, replay {len(traj.target)}")
        qs = coal_audit.configurations(traj.joints, traj.target[::stride])
        ours = [restrict(o, coal_audit.pair_set) for o in ours[::stride]]
        theirs = [coal_audit.contacts(q) for q in qs]
        per_log[name] = {"frames": len(qs), **agreement(ours, theirs)}
        qs_all += qs
        ours_all += ours
        theirs_all += theirs
    out = coal_timing(coal_audit, qs_all, TIMING_RUNS if stride == 1 else VENDOR_TIMING_RUNS)
    checked = qs_all[::BROADPHASE_CHECK_STRIDE]
    out["broadphase_frames_disagreeing"] = sum(not coal_audit.broadphase_agrees(q) for q in checked)
    out["broadphase_frames_checked"] = len(checked)
    out["agreement"] = agreement(ours_all, theirs_all)
    out["agreement"]["per_log"] = per_log
    out["link_pairs"] = coal_audit.link_pairs
    out["geometry_pairs"] = len(coal_audit.pair_of)
    out["pieces"] = coal_audit.pieces_by_kind()
    out["pair_frames_in_contact"] = sum(len(t) for t in theirs_all)
    return out


def fk_check(ctx: dict, coal_audit: CoalAudit, joints: list[str], row: list[float]) -> float:
    """Largest link-origin difference (m) between Pinocchio's FK of the URDF
    and `egotwin fk` at one configuration: the two see the same robot."""
    out = ps.run_json([str(ctx["egotwin"]), "fk", "--robot", ps.ROBOT, "--q", ",".join(repr(v) for v in row)],
                      ps.egotwin_env(ctx))
    if out.get("q") and len(out["q"]) != len(row):
        raise RuntimeError("egotwin fk: coordinate count differs from trajectory.csv")
    pin = coal_audit.pin
    q = coal_audit.configurations(joints, [row])[0]
    pin.framesForwardKinematics(coal_audit.model, coal_audit.data, q)
    worst = 0.0
    for name, pose in out["links"].items():
        if not coal_audit.model.existFrame(name):
            continue
        p = coal_audit.data.oMf[coal_audit.model.getFrameId(name)].translation
        worst = max(worst, float(np.linalg.norm(p - np.asarray(pose["p"], float))))
    return worst


# --------------------------------------------------------------------------
# decompositions: egotwin's (from its cache) and CoACD's
# --------------------------------------------------------------------------

def read_egotwin_cache(path: Path) -> tuple[list[md.Hull], list[float], float]:
    """One entry of egotwin's decomposition cache (twin/decomposition_cache.cc's
    layout: magic, key, hull deviation, pieces with vertices, deviation and
    triangles): the pieces, egotwin's own per-piece deviations (m) and the
    one-hull deviation (m)."""
    data = path.read_bytes()
    if data[:8] != b"EGOCVX03":
        raise RuntimeError(f"{path.name}: not an egotwin decomposition cache entry")
    at = 8 + 8
    (hull_dev,) = struct.unpack_from("<d", data, at)
    at += 8
    (count,) = struct.unpack_from("<I", data, at)
    at += 4
    hulls, devs = [], []
    for _ in range(count):
        (nv,) = struct.unpack_from("<I", data, at)
        (dev,) = struct.unpack_from("<d", data, at + 4)
        at += 12
        v = np.frombuffer(data, "<f8", 3 * nv, at).reshape(nv, 3).copy()
        at += 24 * nv
        (nt,) = struct.unpack_from("<I", data, at)
        at += 4
        rec = np.frombuffer(data, np.dtype([("i", "<i4", 3), ("d", "<f8")]), nt, at)
        at += 20 * nt
        hulls.append(md.Hull(v, rec["i"].astype(np.int64)))
        devs.append(dev)
    return hulls, devs, hull_dev


def match_cache(entries: dict[Path, tuple], mesh: md.Mesh) -> tuple | None:
    """The cache entry made from this mesh: of the entries whose pieces span
    the mesh's bounds (to 0.1 mm), the only one, else the one with the
    largest share of hull vertices within 20 um of the mesh's own vertices
    (the rest are cut points; egotwin's hull points sit a few um off the
    file's) where that share is 30 % or more or larger than any other's
    (equal shares of 30 % or more: meshes of one shape, either entry)."""
    from scipy.spatial import cKDTree

    lo, hi = mesh.vertices.min(0), mesh.vertices.max(0)
    tree = cKDTree(mesh.vertices)
    scored = []
    for entry in entries.values():
        pts = np.vstack([h.vertices for h in entry[0]])
        if max(np.abs(pts.min(0) - lo).max(), np.abs(pts.max(0) - hi).max()) <= 1e-4:
            scored.append((float(np.mean(tree.query(pts)[0] <= 2e-5)), entry))
    scored.sort(key=lambda se: -se[0])
    if len(scored) == 1 or (scored and (scored[0][0] >= 0.3 or scored[0][0] > scored[1][0])):
        return scored[0][1]
    return None


def distinct_meshes(folder: Path, prefix: str) -> list[Path]:
    """The collision meshes of one hand, each distinct file once (several
    phalanges share one mesh)."""
    seen, out = set(), []
    for p in sorted(folder.glob(f"{prefix}*_c.STL")):
        digest = hashlib.sha256(p.read_bytes()).hexdigest()
        if digest not in seen:
            seen.add(digest)
            out.append(p)
    return out


def coacd_decompose(mesh: md.Mesh, quick: bool) -> tuple[list[md.Hull], float]:
    """CoACD with its defaults (concavity threshold 0.05, seed 0;
    https://github.com/SarahWeiii/CoACD README, "Parameters"), or with
    QUICK_COACD's shorter search for --quick: the hulls and the seconds."""
    import coacd

    coacd.set_log_level("error")
    start = time.perf_counter()
    parts = coacd.run_coacd(coacd.Mesh(mesh.vertices, mesh.triangles), seed=0, **(QUICK_COACD if quick else {}))
    seconds = time.perf_counter() - start
    return [md.hull_of(np.asarray(v, np.float64)) for v, _ in parts], seconds


def summarise(per_mesh: dict[str, dict]) -> dict:
    """Totals and worst figures over meshes."""
    vals = list(per_mesh.values())
    if not vals:
        return {}
    samples = sum(v["samples"] for v in vals)
    return {"meshes": len(vals), "pieces": sum(v["pieces"] for v in vals),
            "time_s": sum(v["time_s"] for v in vals) if all(v.get("time_s") is not None for v in vals) else None,
            "max_deviation_mm": max(v["max_deviation_mm"] for v in vals),
            "mean_deviation_mm": sum(v["mean_deviation_mm"] * v["samples"] for v in vals) / samples,
            "max_deviation_all_faces_mm": max(v["max_deviation_all_faces_mm"] for v in vals),
            "pieces_over_tolerance": sum(v["pieces_over_tolerance"] for v in vals),
            "worst_mesh": max(per_mesh, key=lambda k: per_mesh[k]["max_deviation_mm"]),
            "per_mesh": per_mesh}


def ours_decomposition_run(ctx: dict) -> tuple[dict[Path, tuple], float]:
    """egotwin decomposing the right DG-5F's meshes: `egotwin inspect --urdf
    dg5f_right.urdf --json` (its audit builds the hand's pieces) into an
    empty cache folder, then again from that cache; the entries and the
    seconds the decomposition took (cold - warm)."""
    cache = Path(ctx["scratch"]) / "decomposition_right_hand"
    if cache.exists():
        for p in cache.glob("*"):
            p.unlink()
    cache.mkdir(parents=True, exist_ok=True)
    env = ps.egotwin_env(ctx)
    env["EGOTWIN_CACHE_DIR"] = str(cache)
    env["EGOTWIN_MODEL_PATH"] = str(ctx["vendor"])
    args = [str(ctx["egotwin"]), "inspect", "--urdf", str(Path(ctx["vendor"]) / "tesollo_dg5f" / "dg5f_right.urdf"),
            "--json"]
    seconds = []
    for _ in range(2):
        start = time.perf_counter()
        ps.run_tool(args, env)
        seconds.append(time.perf_counter() - start)
    entries = {p: read_egotwin_cache(p) for p in sorted(cache.glob("convex-*.bin"))}
    return entries, seconds[0] - seconds[1]


def worst_vendor_mesh(ctx: dict) -> tuple[Path, tuple] | None:
    """The vendor robot's mesh whose egotwin pieces stand off it the most by
    egotwin's own figure (the bench's vendor max_deviation_mm), and its
    cache entry: from the cache the vendor build wrote."""
    entries = [read_egotwin_cache(p) for p in sorted((Path(ctx["scratch"]) / "decomposition_cache").glob("*.bin"))]
    if not entries:
        return None
    worst = max(entries, key=lambda e: max(e[1], default=0.0))
    pts = np.vstack([h.vertices for h in worst[0]])
    for path in sorted(Path(ctx["vendor"]).rglob("*.[sS][tT][lL]")):
        mesh = md.read_stl(path)
        if len(mesh.vertices) and match_cache({path: worst}, mesh) is not None:
            return path, worst
    return None


def decompose_both(path: Path, entry: tuple | None, quick: bool) -> tuple[dict | None, dict]:
    """egotwin's pieces (a cache entry) and CoACD's for one mesh, measured alike."""
    mesh = md.read_stl(path)
    distance = md.SolidDistance(mesh)
    ours = None
    if entry is not None:
        ours = md.deviation(entry[0], mesh, distance)
        ours.update(pieces=len(entry[0]), reported_max_deviation_mm=max(entry[1], default=0.0) * 1e3,
                    reported_hull_deviation_mm=entry[2] * 1e3)
    hulls, seconds = coacd_decompose(mesh, quick)
    theirs = md.deviation(hulls, mesh, distance)
    theirs.update(pieces=len(hulls), time_s=seconds)
    print(f"collision_peers: {path.name}: ours {ours and round(ours['max_deviation_mm'], 3)} mm, coacd "
          f"{round(theirs['max_deviation_mm'], 3)} mm in {seconds:.1f} s", file=sys.stderr)
    return ours, theirs


def decompositions(ctx: dict) -> dict:
    """CoACD and egotwin on the right DG-5F's distinct collision meshes
    (summed), and apart on the vendor robot's mesh egotwin does worst on."""
    folder = Path(ctx["vendor"]) / "tesollo_dg5f" / "dg5f_description" / "meshes" / "dg5f_right" / "collision"
    meshes = distinct_meshes(folder, HAND_PREFIX)
    entries, ours_s = ours_decomposition_run(ctx)
    chosen = [p for p in meshes if p.stem in QUICK_DECOMPOSITION_MESHES] if ctx["quick"] else meshes
    ours, theirs = {}, {}
    for path in chosen:
        o, t = decompose_both(path, match_cache(entries, md.read_stl(path)), ctx["quick"])
        if o is not None:
            ours[path.stem] = o
        theirs[path.stem] = t
    out_ours = summarise(ours)
    if out_ours:
        out_ours["time_s"] = None if ctx["quick"] else ours_s
        out_ours["time_s_all_distinct_meshes"] = ours_s
        out_ours["cache_entries"] = len(entries)
        out_ours["unmatched_meshes"] = [p.stem for p in chosen if p.stem not in ours]
    threads = {"coacd_omp_num_threads": os.environ.get("OMP_NUM_THREADS", "unset (all cores)"),
               "ours_threads": os.cpu_count(), "note": "egotwin decomposes distinct meshes in parallel (one "
               "thread per core, twin/collision_geometry.cc); CoACD runs here one mesh at a time"}
    out = {"coacd": {**summarise(theirs), "threads": threads}, "ours_decomposition": out_ours,
           "meshes": [p.name for p in chosen], "distinct_meshes": len(meshes)}
    worst = None if ctx["quick"] else worst_vendor_mesh(ctx)
    if worst is not None:
        o, t = decompose_both(worst[0], worst[1], False)
        out["worst_vendor_mesh"] = {"mesh": worst[0].name, "ours": o, "coacd": t}
    return out


# --------------------------------------------------------------------------

def ours_and_fcl(ctx: dict) -> tuple[dict, dict]:
    """collision.ours and collision.fcl from `egotwin-bench audit --json`."""
    env = ps.egotwin_env(ctx)
    if ctx["quick"]:  # no vendor part: its cold decomposition of every vendor mesh takes a minute or more
        env["EGOTWIN_VENDOR_MODELS"] = str(Path(ctx["scratch"]) / "no-vendor-models")
    bench = ps.bench_json(ctx, "audit", env, timeout=3600)
    ours = dict(bench["ours"])
    fcl = dict(bench["fcl"])
    ours["pairs"] = bench.get("pairs")
    ours["agreement_vs_fcl"] = bench.get("agreement")
    ours["speedup_vs_fcl"] = bench.get("speedup_vs_fcl")
    vendor = bench.get("vendor")
    if vendor:
        ours["frames_per_s_vendor"] = 1e3 / vendor["ours_ms_per_pose"]
        fcl["frames_per_s_vendor"] = 1e3 / vendor["fcl_mesh_ms_per_pose"]
        ours["vendor"] = vendor
    return ours, fcl


HOOKS = {
    "audit_timing": ("egotwin audit: the time CollisionAudit::check takes per frame in report.json (or "
                     "egotwin-bench audit --poses trajectory.csv), so ours is timed on the peers' stream"),
    "decomposition": ("egotwin decompose MESH --json: pieces (vertices, faces), seconds and deviation for one "
                      "mesh, instead of reading the decomposition cache's binary entries"),
}
STREAM_NOTE = ("ours/fcl: egotwin-bench audit's own stream (embedded: 30 s of random glove and arm waypoints; "
               "vendor: random right-hand poses); coal: the bundled logs' targets. Ratios across the two "
               "streams until egotwin times its audit on given poses")


def embedded_figures(ctx: dict, seconds: float) -> dict:
    """coal on the embedded models (primitives), all audited pairs."""
    robot = ps.compiled_robot(ctx)
    coal_audit = CoalAudit(robot.urdf, audit_pairs(robot.report))
    first = ps.replay_targets(ctx, Path(ctx["assets"]) / "logs" / f"{LOGS[0]}.jsonl", seconds)
    emb = coal_on_logs(ctx, coal_audit, "embedded", 1, seconds)
    emb["fk_max_difference_m"] = fk_check(ctx, coal_audit, first.joints, first.target[len(first.target) // 2])
    return emb


def vendor_figures(ctx: dict, seconds: float) -> tuple[dict, float]:
    """coal on the vendor meshes, the right hand's own pairs; and the seconds
    egotwin's cold build of the vendor robot took."""
    urdf, report = vendor_robot(ctx)
    hand = audit_pairs(report, lambda p: p["a"].startswith(HAND_PREFIX) and p["b"].startswith(HAND_PREFIX))
    return coal_on_logs(ctx, CoalAudit(urdf, hand), "vendor", VENDOR_STRIDE, seconds), report["_inspect_s"]


def run(ctx: dict) -> dict:
    """The collision figures (module docstring): egotwin-bench peers puts them under "collision"."""
    seconds = QUICK_SECONDS if ctx["quick"] else FULL_SECONDS
    ours, fcl = ours_and_fcl(ctx)
    emb = embedded_figures(ctx, seconds)
    coal = {"version": ps.version_of("coal"), "pinocchio_version": ps.version_of("pin"),
            "query": "collide(), contacts on, 1 contact, security margin 0; pair by pair or dynamic AABB tree",
            "frames_per_s": emb["frames_per_s"], "agreement_jaccard": emb["agreement"]["jaccard"],
            "ours_over_coal_frames_per_s": ps.ratio(ours.get("frames_per_s"), emb["frames_per_s"]),
            "stream_note": STREAM_NOTE, "hooks_wanted": HOOKS, "embedded": emb}
    out: dict = {"ours": ours, "fcl": fcl, "coal": coal, "ratios": {
        "note": "ours / peer frames per second (> 1: ours ahead); " + STREAM_NOTE,
        "coal_frames_per_s": coal["ours_over_coal_frames_per_s"],
        "fcl_frames_per_s": ps.ratio(ours.get("frames_per_s"), fcl.get("frames_per_s"))}}
    if not ctx.get("vendor"):
        return out
    if not ctx["quick"]:
        ven, cold_build_s = vendor_figures(ctx, seconds)
        coal.update(frames_per_s_vendor=ven["frames_per_s"], agreement_jaccard_vendor=ven["agreement"]["jaccard"],
                    ours_over_coal_frames_per_s_vendor=ps.ratio(ours.get("frames_per_s_vendor"),
                                                                ven["frames_per_s"]),
                    vendor=ven)
        out["ratios"]["coal_frames_per_s_vendor"] = coal["ours_over_coal_frames_per_s_vendor"]
        out["ratios"]["fcl_frames_per_s_vendor"] = ps.ratio(ours.get("frames_per_s_vendor"),
                                                            fcl.get("frames_per_s_vendor"))
    dec = decompositions(ctx)
    out["coacd"] = {"version": ps.version_of("coacd"), **dec["coacd"]}
    out["ours_decomposition"] = dec["ours_decomposition"]
    out["decomposition_meshes"] = dec["meshes"]
    if "worst_vendor_mesh" in dec:
        out["worst_vendor_mesh"] = dec["worst_vendor_mesh"]
    if dec["ours_decomposition"]:
        if not ctx["quick"]:
            out["ours_decomposition"]["vendor_robot_cold_build_s"] = cold_build_s
        if ours.get("vendor"):
            out["ours_decomposition"]["bench_decomposition"] = ours["vendor"].get("decomposition")
        out["ratios"]["decomposition_max_deviation_mm"] = ps.ratio(out["ours_decomposition"]["max_deviation_mm"],
                                                                   out["coacd"].get("max_deviation_mm"))
    return out


if __name__ == "__main__":
    ps.standalone(run, __doc__)
