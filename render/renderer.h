// The OpenGL 3.3 core renderer: a Scene seen from a camera, into an FBO, read
// back as RGB, metric depth and segment ids. GL calls live here only.
//
// Ports: in  Scene (items, poses), a CameraDesc and its pose X_WC (optical
//            frame: x right, y down, z forward), RendererOptions;
//        out RenderedFrame: Image (RGB8), DepthImage (m), SegmentationImage.
// Called by the render command, the demo and the benchmark, on the thread
// that owns the EglContext.
//
// Pinhole cameras are rendered directly with a projection made from fx, fy,
// cx, cy (OpenCV pixel centres). Cameras with distortion (a pinhole's
// k1..k3, p1, p2, or the fisheye model) are rendered as undistorted pinhole
// views, then every output pixel is remapped through the inverse camera model
// (tables made once per camera): one wider view for a distorted pinhole; for
// the fisheye the cube-map faces its field of view reaches, each cropped to
// the part it sees (a 160-degree lens never needs the back face and only the
// front half of the four side faces). Colour is bilinear, segment ids
// nearest, depth bilinear in 1/z where the four samples lie on one surface.
#pragma once

#include <Eigen/Geometry>

#include <cstddef>
#include <memory>

#include "render/egl_context.h"
#include "render/image.h"
#include "render/scene.h"
#include "twin/robot_description.h"

namespace egotwin::render {

struct RendererOptions {
  double near = 0.01;  // m, clip distance along each view's axis
  double far = 20.0;   // m
  twin::Rgba background = {0, 0, 0, 1};
  // Levels of detail: meshes are drawn simplified (meshoptimizer) to this
  // fraction of their triangles, never below lod_min_triangles; 1 draws the
  // full meshes. Simplified once per mesh, at its first upload.
  double lod_ratio = 1.0;
  std::size_t lod_min_triangles = 64;
  double lod_max_error = 0.01;  // relative to each mesh's extent
  // Remapped cameras: undistorted views at this many pixels per output pixel
  // at the image centre (1: as fine as the output there).
  double oversample = 1.0;
  bool cull_back_faces = false;  // URDF meshes are not always closed or consistently wound
};

// Which images to read back (each costs a read-back and, when remapped, a remap).
struct RenderPasses {
  bool color = true;
  bool depth = true;
  bool segmentation = true;
};

struct RenderedFrame {
  Image color;                     // empty when not asked for
  DepthImage depth;                // convention: optical axis (pinhole) or ray (fisheye)
  SegmentationImage segmentation;  // Scene segment ids
};

struct RenderStats {
  std::size_t views = 0;      // pinhole views drawn in the last render (cube faces count one each)
  std::size_t draws = 0;      // draw calls in the last render
  std::size_t triangles = 0;  // triangles submitted in the last render (after culling and LOD)
  std::size_t meshes_uploaded = 0;      // distinct meshes in GPU buffers
  std::size_t triangles_uploaded = 0;   // their triangles, after LOD
};

class Renderer {
 public:
  // Uses `context` (which must outlive the renderer); makes it current.
  explicit Renderer(const EglContext& context, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Throws std::invalid_argument for a camera with no size or focal length.
  RenderedFrame render(const Scene& scene, const twin::CameraDesc& camera,
                       const Eigen::Isometry3d& X_WC, const RenderPasses& passes = {});

  const RendererOptions& options() const;
  const RenderStats& stats() const;
  // Frees the GPU buffers of meshes no scene holds any more.
  void releaseUnusedMeshes();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace egotwin::render
