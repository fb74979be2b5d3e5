"""egotwin: a digital twin of the Galaxea R1 Pro with dexterous hands, for teleoperation data.

The C++ core (``egotwin._core``) does the work; this package gives it NumPy
in and out. Frames and units follow the C++ core (docs/python.md): W is the
robot's root link frame, lengths are in metres, angles in radians, glove
values in degrees (Manus ergonomics, enum order), poses are 4x4 homogeneous
matrices X_AB (B in A).

    import egotwin
    robot = egotwin.Robot("r1pro_tesollo")
    X_WL = robot.link_poses(robot.neutral())          # (1, links, 4, 4)
    hand = egotwin.HandMap("manus_dg5f_egopi", robot, "right")
    result = hand.map(glove_deg)                       # (N, 20) -> (N, nq)
"""
from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional, Sequence, Union

import numpy as np


def _find_assets() -> Optional[str]:
    # An installed wheel keeps the assets in the environment's share/egotwin/assets
    # (beside the `egotwin` executable's bin/); a build tree finds the source's.
    for prefix in (sys.prefix, sys.base_prefix):
        candidate = Path(prefix) / "share" / "egotwin" / "assets"
        if (candidate / "robots").is_dir():
            return str(candidate)
    return None


if "EGOTWIN_ASSETS" not in os.environ:
    _assets = _find_assets()
    if _assets:
        os.environ["EGOTWIN_ASSETS"] = _assets

from . import _core  # noqa: E402
from ._core import ArmIk, CollisionAudit, ModelError, Robot  # noqa: E402,F401

__all__ = [
    "Robot", "HandMap", "MapResult", "ArmIk", "CollisionAudit", "Contacts", "ModelError",
    "keypoints_to_angles", "hamer_map_input", "human_hand_keypoints", "FingertipRetargeter", "FingertipResult",
    "check_self_collision",
    "replay", "ReplayResult", "audit", "render", "export", "Renderer", "RenderedView",
]

Progress = Optional[Callable[[str, int, int], None]]


def _f64(a, name: str) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if not np.all(np.isfinite(arr)) and name != "values":
        raise ValueError(f"{name}: every value must be finite")
    return arr


@dataclass(frozen=True)
class MapResult:
    """A hand map's targets for N samples.

    q: (N, nq) rad, the base configuration with the hand's targets (after
    clamping) and their mimic followers written in; clamped: (N, nq) bool,
    the coordinates clamped to their limits; unclamped: (N, nq) rad, the
    targets before clamping (NaN where the map writes nothing); valid: (N,)
    bool, False where the sample was refused (a glitch: non-finite or beyond
    the map's max_abs_input) and the last targets were held.
    """

    q: np.ndarray
    clamped: np.ndarray
    unclamped: np.ndarray
    valid: np.ndarray


class HandMap(_core.HandMap):
    """A hand map bound to one hand of a robot (docs/hand-maps.md)."""

    def map(self, values, base=None) -> MapResult:
        """Maps (N, 20) samples, in the map's input units (Manus: deg; keypoint angles: rad).

        base: the configuration (nq,) the targets are written into; default the neutral one.
        """
        q, clamped, unclamped, valid = self._map(
            _f64(values, "values"), _f64(base if base is not None else np.empty(0), "base"))
        return MapResult(q, clamped.astype(bool), unclamped, valid.astype(bool))


def keypoints_to_angles(keypoints, side: str):
    """(N, 21, 3) hand keypoints (m, HaMeR/MANO order, any frame) to (N, 20) anatomical
    angles (rad, Manus slot order) and ok (N,) bool (False: degenerate keypoints, zeros)."""
    angles, ok = _core._keypoints_to_angles(_f64(keypoints, "keypoints"), side)
    return angles, ok.astype(bool)


def hamer_map_input(keypoints, side: str):
    """(N, 21, 3) keypoints (m) to the HaMeR map's input: (N, 20) angles (rad, DG-5F joint
    order rj_dg_1_1 .. rj_dg_5_4) and ok (N,) bool."""
    angles, ok = _core._hamer_map_input(_f64(keypoints, "keypoints"), side)
    return angles, ok.astype(bool)


def human_hand_keypoints(angles, side: str, hand_length: float = 0.19) -> np.ndarray:
    """(N, 20) anatomical angles (rad, Manus slot order) to the (N, 21, 3) keypoints (m, HaMeR/MANO
    order, wrist frame) of the standard human hand of that length (m; docs/human-hand.md)."""
    return _core._human_hand_keypoints(_f64(angles, "angles"), side, float(hand_length))


@dataclass(frozen=True)
class FingertipResult:
    """q: (N, nq) rad, the base configuration with the hand written in; success: (N,) bool;
    residual: (N,) m, RMS over the five tips; iterations: (N,)."""

    q: np.ndarray
    success: np.ndarray
    residual: np.ndarray
    iterations: np.ndarray


class FingertipRetargeter(_core.FingertipRetargeter):
    """Fingertip-vector retargeting onto one robot hand (docs/retargeting.md)."""

    def retarget(self, keypoints, base=None) -> FingertipResult:
        """(N, 21, 3) keypoints (m, wrist frame) as one stream, each frame warm-started from the last."""
        q, ok, residual, iterations = self._retarget(
            _f64(keypoints, "keypoints"), _f64(base if base is not None else np.empty(0), "base"))
        return FingertipResult(q, ok.astype(bool), residual, iterations)


@dataclass(frozen=True)
class Contacts:
    """Audited pairs closer than the margin, one row per (frame, pair).

    frame: (M,) index into the poses; pair: (M,) index into CollisionAudit.pairs;
    distance: (M,) m, signed (< 0: penetration, depth = -distance); p_a, p_b:
    (M, 3) m, the nearest points on each link in W.
    """

    frame: np.ndarray
    pair: np.ndarray
    distance: np.ndarray
    p_a: np.ndarray
    p_b: np.ndarray

    @property
    def depth(self) -> np.ndarray:
        """(M,) m, penetration depth (0 for pairs apart)."""
        return np.maximum(-self.distance, 0.0)


def check_self_collision(audit: CollisionAudit, q, margin: float = 0.0) -> Contacts:
    """Every audited pair closer than margin (m) in each configuration of q (N, nq)."""
    return Contacts(*audit._check(_f64(q, "q"), float(margin)))


@dataclass(frozen=True)
class ReplayResult:
    """A replayed log. t: (N,) s; q_target, q_achieved: (N, nq) rad; X_head_wrist_target,
    X_head_wrist_achieved: (N, 2, 4, 4) per side [left, right], the wrist in the head frame;
    ik_success: (N, 2) bool; summary: what summary.json holds."""

    t: np.ndarray
    q_target: np.ndarray
    q_achieved: np.ndarray
    X_head_wrist_target: np.ndarray
    X_head_wrist_achieved: np.ndarray
    ik_success: np.ndarray
    summary: dict


PathLike = Union[str, os.PathLike]


def replay(log: PathLike, *, robot: str = "", mapping: str = "", hands: str = "both", out: Optional[PathLike] = None,
           physics: bool = True, self_contact: bool = True, rate: float = 100.0, from_: str = "",
           model_source: str = "", progress: Progress = None) -> ReplayResult:
    """Replays a teleop log through the hand maps and arm IK into the Bullet twin under PD at 1 kHz,
    as `egotwin replay` does; with out, also writes its files there."""
    summary, t, qt, qa, xt, xa, ik = _core._replay(
        os.fspath(log), from_, robot, model_source, mapping, hands, os.fspath(out) if out else "", physics,
        self_contact, rate, progress)
    return ReplayResult(t, qt, qa, xt, xa, ik.astype(bool), json.loads(summary))


def audit(log: PathLike, out: PathLike, *, robot: str = "", mappings: Sequence[str] = (), hands: str = "both",
          rate: float = 100.0, from_: str = "", model_source: str = "", progress: Progress = None) -> dict:
    """Audits every mapped hand pose of a log, as `egotwin audit` does: report.json's content
    (its files in out)."""
    return json.loads(_core._audit(os.fspath(log), from_, robot, model_source, ",".join(mappings), hands,
                                   os.fspath(out), rate, progress))


def render(log: PathLike, out: PathLike, *, robot: str = "", scene: str = "auto", cameras: Sequence[str] = (),
           every: int = 10, human: bool = False, duration: float = 0.0, video: bool = True,
           video_codec: str = "auto", model_source: str = "", progress: Progress = None) -> dict:
    """Renders a replay headless, as `egotwin render` does, into out; returns its summary."""
    return json.loads(_core._render(os.fspath(log), os.fspath(out), robot, model_source, scene, ",".join(cameras),
                                    every, human, duration, video, video_codec, progress))


def export(logs: Sequence[PathLike], out: PathLike, *, format: str = "lerobot", fps: float = 30.0,
           robot: str = "", cameras: Sequence[str] = (), embodiment: str = "robot", duration: float = 0.0,
           video_codec: str = "auto", model_source: str = "", progress: Progress = None) -> dict:
    """Exports logs as a dataset (LeRobot v3.0, v2.1 or ALOHA HDF5), as `egotwin export` does."""
    return json.loads(_core._export([os.fspath(p) for p in logs], os.fspath(out), format, fps, robot, model_source,
                                    ",".join(cameras), embodiment, duration, video_codec, progress))


@dataclass(frozen=True)
class RenderedView:
    """color: (H, W, 3) uint8 RGB; depth: (H, W) float32 m (pinhole: along the optical axis;
    fisheye: along the ray; 0: nothing hit); segmentation: (H, W) uint16 ids into segment_names."""

    color: np.ndarray
    depth: np.ndarray
    segmentation: np.ndarray
    segment_names: list


if hasattr(_core, "Renderer"):
    class Renderer(_core.Renderer):
        """Draws a robot from its own cameras (ego ZED Mini, 160-degree wrist fisheyes) headless."""

        def render(self, q, camera: str) -> RenderedView:
            """The robot at q (nq,) from `camera` (one of Robot.camera_names)."""
            return RenderedView(*self._render(_f64(q, "q"), camera))
