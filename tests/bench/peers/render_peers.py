"""Rendering peer: MuJoCo's offscreen OpenGL renderer on EGL (MUJOCO_GL=egl;
Mesa llvmpipe on a machine without a GPU) drawing the vendor Galaxea R1 Pro
(galaxea_r1pro/r1pro_placeholder_base.urdf of the vendor models, its STL
meshes) the way egotwin-bench render's `vendor_r1pro` measures egotwin
(tests/bench/render_bench.cc), beside egotwin's figure from the same run.

The view is the render bench's (tests/bench/render_bench.cc, frontView): a
pinhole camera 1.8 m in front of the robot looking back at it, egotwin's ego
intrinsics halved (640x480); egotwin-bench render sends it to run_view
(`--view FILE`) and reports ours, a bare-GL floor and MuJoCo from that one
run; run() here reads them back. (zed_link, the head camera's own frame,
sits inside the vendor head mesh: neither renderer sees the robot from it.)
One untimed warm-up frame (mesh upload), then N frames timed.

Per frame egotwin reads back RGB, metric depth and per-link ids. MuJoCo's
closest equivalent, timed as `fps`: one colour pass read back with its depth
buffer (mjr_readPixels), the depth turned into metres, and one segmentation
pass (mjRND_SEGMENT | mjRND_IDCOLOR) read back and decoded into ids.
`fps_rgb` is the colour pass alone. Only the URDF's visual geoms are drawn
(geom group 1; MuJoCo puts the collision copies in group 0, hidden here).
MuJoCo draws every geom in the scene each frame (no culling):
`triangles` is the sum of their mesh faces; egotwin culls per item and
reports the triangles it drew.

MuJoCo reads STL and OBJ (not COLLADA): the R1 Pro's meshes are all STL;
what it loads is listed under `meshes_loaded` (and `meshes_skipped`).

`render_peers.py --view FILE` answers egotwin-bench render's own request
(tests/bench/render_bench.cc: a URDF, intrinsics, frames and the camera pose
X_WC) with MuJoCo's figures for that view, as one JSON object.
"""

from __future__ import annotations

import math
import os
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported anywhere
sys.dont_write_bytecode = True  # run by egotwin-bench render from the source tree

import peer_support as ps

VENDOR_URDF = "galaxea_r1pro/r1pro_placeholder_base.urdf"
CAMERA_LINK = "zed_link"
FRAMES = 20
QUICK_FRAMES = 5
# (width, height, fx = fy): egotwin's ego camera (r1pro_tesollo.yaml) at
# HD720 and halved, the two vendor_r1pro views of the render bench.
VIEWS = {"ego_640x480": (640, 480, 350.0), "ego_1280x720": (1280, 720, 700.0)}
READABLE_MESHES = (".stl", ".obj", ".msh")  # MuJoCo's mesh formats (XML reference, mesh/file)


def vendor_urdf_text(urdf: Path) -> tuple[str, list[str], list[str]]:
    """The vendor URDF with absolute mesh paths and MuJoCo's compiler options
    (https://mujoco.readthedocs.io/en/stable/XMLreference.html#compiler):
    visuals kept (discardvisual false), every link a body (fusestatic false);
    meshes MuJoCo cannot read are dropped with their geoms. Returns the text
    and the meshes loaded and skipped."""
    root = ET.parse(urdf).getroot()
    loaded, skipped = [], []
    for link in root.findall("link"):
        for kind in ("visual", "collision"):
            for element in link.findall(kind):
                mesh = element.find("geometry/mesh")
                if mesh is None:
                    continue
                path = (urdf.parent / mesh.get("filename")).resolve()
                if path.suffix.lower() in READABLE_MESHES and path.exists():
                    mesh.set("filename", str(path))
                    if kind == "visual":
                        loaded.append(path.name)
                else:
                    link.remove(element)
                    if kind == "visual":
                        skipped.append(path.name)
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", discardvisual="false", fusestatic="false", strippath="false")
    return ET.tostring(root, encoding="unicode"), loaded, skipped


# MuJoCo's camera looks along its -z with y up, an optical frame along +z
# with y down: the camera is the optical frame turned half a turn about x.
OPTICAL_TO_MUJOCO_CAMERA = ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0))


def build_model(mujoco, text: str, width: int, height: int, X_WC: list[list[float]] | None = None):
    """The model with a camera "ego": on zed_link (an optical frame), or
    where X_WC (4x4, an optical frame in the root link's frame) puts it.
    The offscreen buffer fits the view."""
    import numpy as np

    spec = mujoco.MjSpec.from_string(text)
    if X_WC is None:
        body = spec.body(CAMERA_LINK)
        if body is None:
            raise RuntimeError(f"no link {CAMERA_LINK}")
        body.add_camera(name="ego", pos=[0, 0, 0], quat=[0, 1, 0, 0])
    else:
        X = np.array(X_WC, dtype=float)
        R = X[:3, :3] @ np.array(OPTICAL_TO_MUJOCO_CAMERA)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, R.flatten())
        spec.worldbody.add_camera(name="ego", pos=X[:3, 3].tolist(), quat=quat.tolist())
    model = spec.compile()
    model.vis.global_.offwidth = max(width, model.vis.global_.offwidth)
    model.vis.global_.offheight = max(height, model.vis.global_.offheight)
    return model


def right_arm_coordinates(mujoco, model) -> list[tuple[int, int]]:
    """(qpos address, coordinate index) of the right arm's joints."""
    out = []
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        if name.startswith("right_arm_joint"):
            out.append((int(model.jnt_qposadr[j]), j))
    return out


@dataclass
class Views:
    """What one timed render loop needs."""

    context: object
    scene: object
    option: object
    camera: object
    viewport: object


def make_views(mujoco, model, width: int, height: int) -> tuple[object, Views]:
    """An EGL context, MuJoCo's render context on its offscreen buffer, a
    scene, and visual geoms only (group 1)."""
    gl = mujoco.GLContext(width, height)
    gl.make_current()
    context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
    mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, context)
    scene = mujoco.MjvScene(model, maxgeom=4 * model.ngeom + 100)
    option = mujoco.MjvOption()
    option.geomgroup[:] = 0
    option.geomgroup[1] = 1
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
    camera.fixedcamid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "ego")
    return gl, Views(context, scene, option, camera, mujoco.MjrRect(0, 0, width, height))


def measure(mujoco, model, width: int, height: int, fy: float, frames: int, with_depth_ids: bool) -> dict:
    """Frames per second over `frames` frames after one warm-up frame."""
    import numpy as np

    model.cam_fovy[0] = math.degrees(2 * math.atan(height / 2 / fy))
    data = mujoco.MjData(model)
    arm = right_arm_coordinates(mujoco, model)
    gl, v = make_views(mujoco, model, width, height)
    rgb = np.empty((height, width, 3), np.uint8)
    depth = np.empty((height, width), np.float32)
    ids = np.empty((height, width, 3), np.uint8)
    segment = np.zeros((height, width), np.int32)
    extent = model.stat.extent
    near, far = model.vis.map.znear * extent, model.vis.map.zfar * extent
    perturb = mujoco.MjvPerturb()
    seg = (mujoco.mjtRndFlag.mjRND_SEGMENT, mujoco.mjtRndFlag.mjRND_IDCOLOR)

    def frame(k: int) -> None:
        for adr, c in arm:
            data.qpos[adr] = 0.3 * math.sin(0.2 * k + c)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_camlight(model, data)  # the camera's pose from its body's
        mujoco.mjv_updateScene(model, data, v.option, perturb, v.camera, mujoco.mjtCatBit.mjCAT_ALL, v.scene)
        mujoco.mjr_render(v.viewport, v.scene, v.context)
        if not with_depth_ids:
            mujoco.mjr_readPixels(rgb, None, v.viewport, v.context)
            return
        mujoco.mjr_readPixels(rgb, depth, v.viewport, v.context)
        # The depth buffer (0..1, perspective) in metres along the optical axis.
        np.divide(near, 1 - depth * (1 - near / far), out=depth)
        for flag in seg:
            v.scene.flags[flag] = 1
        mujoco.mjr_render(v.viewport, v.scene, v.context)
        mujoco.mjr_readPixels(ids, None, v.viewport, v.context)
        for flag in seg:
            v.scene.flags[flag] = 0
        # Ids as MuJoCo encodes them: geom id + 1 in the colour's bytes, 0 = none.
        np.copyto(segment, ids[..., 0] + (ids[..., 1].astype(np.int32) << 8) + (ids[..., 2].astype(np.int32) << 16))

    try:
        start = time.perf_counter()
        frame(0)
        first_ms = (time.perf_counter() - start) * 1000
        start = time.perf_counter()
        for k in range(1, frames + 1):
            frame(k)
        seconds = time.perf_counter() - start
        drawn = drawn_triangles(mujoco, model, v)
    finally:
        v.context.free()
        gl.free()
    out = {"fps": frames / seconds, "ms_per_frame": 1000 * seconds / frames, "first_frame_ms": first_ms,
           "triangles": drawn}
    if with_depth_ids:
        out["covered_pixels"] = float((segment > 0).mean())  # of the last frame: how much of the view is robot
    return out


def drawn_triangles(mujoco, model, v: Views) -> int:
    """Mesh faces of the geoms in the last scene (MuJoCo draws them all)."""
    total = 0
    for i in range(v.scene.ngeom):
        g = v.scene.geoms[i]
        if g.type == mujoco.mjtGeom.mjGEOM_MESH and g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
            mesh = model.geom_dataid[g.objid]
            if mesh >= 0:
                total += int(model.mesh_facenum[mesh])
    return total


def gl_renderer() -> str:
    """The GL_RENDERER string of the current context."""
    from OpenGL import GL

    return GL.glGetString(GL.GL_RENDERER).decode()


def run_view(view: dict) -> dict:
    """The render bench's request (tests/bench/render_bench.cc, mujocoRender):
    {urdf, width, height, fx, fy, cx, cy, frames, X_WC (16 numbers, row
    major)}: MuJoCo on that URDF from that camera, as measure() times it."""
    import mujoco

    width, height, fy = int(view["width"]), int(view["height"]), float(view["fy"])
    X_WC = [view["X_WC"][4 * r: 4 * r + 4] for r in range(4)]
    text, loaded, skipped = vendor_urdf_text(Path(view["urdf"]))
    frames = int(view.get("frames", FRAMES))
    model = build_model(mujoco, text, width, height, X_WC)
    full = measure(mujoco, model, width, height, fy, frames, with_depth_ids=True)
    rgb = measure(mujoco, model, width, height, fy, frames, with_depth_ids=False)
    out = {"version": mujoco.__version__, "fps": full["fps"], "fps_rgb": rgb["fps"], "width": width,
           "height": height, "triangles": full["triangles"], "covered_pixels": full["covered_pixels"],
           "frames": frames, "meshes_loaded": len(loaded), "meshes_skipped": skipped,
           "passes": "color with depth, segmentation (fps); color alone (fps_rgb)"}
    if abs(float(view["cx"]) - width / 2) > 0.5 or abs(float(view["cy"]) - height / 2) > 0.5:
        out["note"] = "principal point off the centre: MuJoCo's camera here is centred (fovy from fy)"
    return out


def run(ctx: dict) -> dict:
    """The render bench's own comparison, one `egotwin-bench render` run: ours,
    the bare-GL floor (the same triangles, one flat shader) and MuJoCo (this
    module's run_view, asked by the bench) on the vendor R1 Pro from the same
    camera in front of it (render_bench.cc frontView), at 640x480."""
    if not ctx.get("vendor"):
        return {"error": "no vendor models folder (--vendor or EGOTWIN_VENDOR_MODELS)"}
    bench = ps.bench_json(ctx, "render")
    if "error" in bench:
        return {"error": bench["error"]}
    vendor = bench.get("vendor_r1pro")
    if not vendor or "ours" not in vendor:
        return {"error": "egotwin-bench render gave no vendor_r1pro figures (vendor models not found?)"}
    out = {"model": VENDOR_URDF, "view": "front_640x480 (render_bench.cc frontView)",
           "gl_renderer": bench.get("gl_renderer"), "ours": vendor["ours"], "bare_gl": vendor["bare_gl"],
           "mujoco": vendor["mujoco"], "ratio_vs_bare_gl": bench.get("ratio_vs_bare_gl"),
           "ours_1280x720": vendor["full"]["front_1280x720"]}
    if "error" not in vendor["mujoco"]:
        out["ratios"] = {"fps": ps.ratio(vendor["ours"]["fps"], vendor["mujoco"]["fps"]),
                         "fps_vs_rgb_only": ps.ratio(vendor["ours"]["fps"], vendor["mujoco"]["fps_rgb"])}
    return out


def main() -> None:
    """`--view FILE` answers the render bench's request; otherwise the common options."""
    import argparse
    import json

    if "--view" in sys.argv:
        parser = argparse.ArgumentParser(description="MuJoCo's figures for one view of egotwin-bench render")
        parser.add_argument("--view", required=True, help="the request, a JSON file")
        args = parser.parse_args()
        with ps.stdout_to_stderr():
            result = run_view(json.loads(Path(args.view).read_text()))
        print(json.dumps(result))
        return
    ps.standalone(run, __doc__)


if __name__ == "__main__":
    main()
