#include "render/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "render/camera_projection.h"
#include "render/mesh_lod.h"

namespace egotwin::render {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model_view;
uniform mat4 u_projection;
out vec3 v_view;
void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_view = p.xyz;
  gl_Position = u_projection * p;
}
)";

// Flat shading from the view-space derivatives (the meshes carry no
// normals); a headlight at the camera plus ambient; both sides lit alike.
const char* kFragmentShader = R"(#version 330 core
in vec3 v_view;
uniform vec4 u_color;
uniform uint u_segment;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_segment;
layout(location = 2) out uint o_z;
void main() {
  vec3 n = normalize(cross(dFdx(v_view), dFdy(v_view)));
  float lambert = abs(dot(n, normalize(v_view)));
  o_color = vec4(u_color.rgb * (0.35 + 0.65 * lambert), 1.0);
  o_segment = u_segment;
  o_z = floatBitsToUint(v_view.z);
}
)";

GLuint compile(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("Renderer: shader does not compile: ") + log);
  }
  return s;
}

// A pinhole view: what one FBO pass renders. Principal point and size
// crop it to the part of the view a remap reads.
struct View {
  Eigen::Matrix3d R_CV = Eigen::Matrix3d::Identity();  // view axes in the camera frame
  double fx = 0, fy = 0, cx = 0, cy = 0;               // px
  int width = 0, height = 0;                           // px
};

// Per output pixel of a remapped camera: where it reads, and the factor
// from the view's z to the output's depth.
struct Sample {
  int view = -1;    // -1: outside the field of view
  float x = 0, y = 0;  // px in the view
  float depth_scale = 0;
};

struct RemapTable {
  std::vector<View> views;
  std::vector<Sample> samples;  // width * height
};

struct GpuMesh {
  std::shared_ptr<const twin::TriangleMesh> source;  // keeps the key alive
  GLuint vao = 0, vbo = 0, ibo = 0;
  struct Part {
    std::size_t offset = 0;  // bytes into the index buffer
    GLsizei count = 0;       // indices
  };
  std::vector<Part> parts;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding sphere, mesh frame, m
  double radius = 0;
  std::size_t triangles = 0;
};

struct Target {
  int width = 0, height = 0;
  GLuint fbo = 0, color = 0, segment = 0, z = 0, depth = 0;
};

// The raw read-back of one view, rows top first (the projection puts image
// row v at GL row v).
struct ViewPixels {
  std::vector<std::uint8_t> rgba;
  std::vector<float> z;  // m along the view axis; 0: nothing
  std::vector<std::uint16_t> segment;
};

std::string cameraKey(const twin::CameraDesc& c, double oversample) {
  std::ostringstream s;
  s.precision(17);
  s << static_cast<int>(c.model) << ' ' << c.width << ' ' << c.height << ' ' << c.fx << ' ' << c.fy << ' '
    << c.cx << ' ' << c.cy << ' ' << c.fov_deg << ' ' << oversample;
  for (double d : c.distortion) s << ' ' << d;
  return s.str();
}

bool hasDistortion(const twin::CameraDesc& c) {
  return std::any_of(c.distortion.begin(), c.distortion.end(), [](double d) { return d != 0; });
}

Eigen::Matrix3d faceRotation(int face) {
  // Faces +z (front), +x, -x, +y, -y, -z; each an optical frame (x right,
  // y down, z forward) whose z looks along the face's axis.
  static const Eigen::Vector3d axis[6] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, -1}};
  static const Eigen::Vector3d up[6] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}, {0, 1, 0}};
  Eigen::Matrix3d R;
  R.col(2) = axis[face];
  R.col(1) = up[face];
  R.col(0) = R.col(1).cross(R.col(2));
  return R;
}

int dominantFace(const Eigen::Vector3d& r) {
  const Eigen::Vector3d a = r.cwiseAbs();
  if (a.z() >= a.x() && a.z() >= a.y()) return r.z() > 0 ? 0 : 5;
  if (a.x() >= a.y()) return r.x() > 0 ? 1 : 2;
  return r.y() > 0 ? 3 : 4;
}

constexpr int kMaxViewSize = 8192;  // px

// The undistorted views a remapped camera reads and its per-pixel table.
RemapTable makeRemapTable(const twin::CameraDesc& c, double oversample) {
  const bool fisheye = c.model == twin::CameraModel::kFisheye;
  const double f = oversample * std::max(c.fx, c.fy);  // px per unit of tan at each view's centre
  const int nviews = fisheye ? 6 : 1;
  std::vector<View> candidates(nviews);
  for (int k = 0; k < nviews; ++k) {
    candidates[k].R_CV = fisheye ? faceRotation(k) : Eigen::Matrix3d::Identity();
    candidates[k].fx = candidates[k].fy = f;
  }
  std::vector<Sample> samples(static_cast<std::size_t>(c.width) * c.height);
  std::vector<Eigen::AlignedBox2d> bounds(nviews);
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const auto ray = unproject(c, Eigen::Vector2d(u, v));
      if (!ray || (!fisheye && ray->z() <= 0)) continue;
      const int k = fisheye ? dominantFace(*ray) : 0;
      const Eigen::Vector3d r = candidates[k].R_CV.transpose() * *ray;
      if (r.z() <= 1e-9) continue;
      Sample& s = samples[static_cast<std::size_t>(v) * c.width + u];
      s.view = k;
      s.x = static_cast<float>(f * r.x() / r.z());  // principal point 0 for now
      s.y = static_cast<float>(f * r.y() / r.z());
      // ray: distance = z_view / cos(angle to the view axis); optical axis:
      // the camera's z = that distance times the ray's z.
      const double to_distance = r.norm() / r.z();
      s.depth_scale = static_cast<float>(fisheye ? to_distance : to_distance * ray->z() / ray->norm());
      bounds[k].extend(Eigen::Vector2d(s.x, s.y));
    }
  // Crop each view to what its samples read (bilinear: one pixel beyond).
  RemapTable table;
  std::vector<int> index(nviews, -1);
  for (int k = 0; k < nviews; ++k) {
    if (bounds[k].isEmpty()) continue;
    View view = candidates[k];
    const double x0 = std::floor(bounds[k].min().x()) - 1, y0 = std::floor(bounds[k].min().y()) - 1;
    view.width = static_cast<int>(std::floor(bounds[k].max().x()) - x0) + 2;
    view.height = static_cast<int>(std::floor(bounds[k].max().y()) - y0) + 2;
    if (view.width > kMaxViewSize || view.height > kMaxViewSize)
      throw std::invalid_argument("Renderer: camera '" + c.name + "': its undistorted view would be " +
                                  std::to_string(view.width) + " x " + std::to_string(view.height) +
                                  " px (distortion too strong for a pinhole view)");
    view.cx = -x0;
    view.cy = -y0;
    index[k] = static_cast<int>(table.views.size());
    table.views.push_back(view);
  }
  for (Sample& s : samples)
    if (s.view >= 0) {
      const View& view = table.views[index[s.view]];
      s.x += static_cast<float>(view.cx);
      s.y += static_cast<float>(view.cy);
      s.view = index[s.view];
    }
  table.samples = std::move(samples);
  return table;
}

}  // namespace

struct Renderer::Impl {
  const EglContext& context;
  RendererOptions options;
  RenderStats stats;
  GLuint program = 0;
  GLint u_model_view = -1, u_projection = -1, u_color = -1, u_segment = -1;
  std::unordered_map<const twin::TriangleMesh*, GpuMesh> meshes;
  std::map<std::pair<int, int>, Target> targets;
  std::map<std::string, RemapTable> tables;

  Impl(const EglContext& c, const RendererOptions& o) : context(c), options(o) {}

  const GpuMesh& upload(const std::shared_ptr<const twin::TriangleMesh>& mesh) {
    auto it = meshes.find(mesh.get());
    if (it != meshes.end()) return it->second;
    std::shared_ptr<const twin::TriangleMesh> drawn;
    if (options.lod_ratio < 1)
      drawn = simplifyMesh(mesh, {options.lod_ratio, options.lod_min_triangles, options.lod_max_error});
    else
      drawn = weldMesh(*mesh);
    GpuMesh g;
    g.source = mesh;
    std::vector<Eigen::Vector3f> vertices;
    std::vector<std::uint32_t> indices;
    for (const twin::MeshPart& part : drawn->parts) {
      const auto base = static_cast<std::uint32_t>(vertices.size());
      g.parts.push_back({indices.size() * sizeof(std::uint32_t), static_cast<GLsizei>(part.indices.size())});
      vertices.insert(vertices.end(), part.vertices.begin(), part.vertices.end());
      for (std::uint32_t i : part.indices) indices.push_back(base + i);
    }
    g.triangles = indices.size() / 3;
    const auto [lo, hi] = mesh->bounds();
    if (!vertices.empty()) {
      g.centre = (0.5f * (lo + hi)).cast<double>();
      for (const auto& v : vertices) g.radius = std::max(g.radius, (v.cast<double>() - g.centre).norm());
    }
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(Eigen::Vector3f), vertices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
    glGenBuffers(1, &g.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t), indices.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
    stats.meshes_uploaded++;
    stats.triangles_uploaded += g.triangles;
    return meshes.emplace(mesh.get(), std::move(g)).first->second;
  }

  void release(GpuMesh& g) {
    glDeleteBuffers(1, &g.vbo);
    glDeleteBuffers(1, &g.ibo);
    glDeleteVertexArrays(1, &g.vao);
  }

  Target& target(int width, int height) {
    Target& t = targets[{width, height}];
    if (t.fbo) return t;
    t.width = width;
    t.height = height;
    glGenFramebuffers(1, &t.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    auto attach = [&](GLuint& rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    };
    attach(t.color, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    attach(t.segment, GL_R16UI, GL_COLOR_ATTACHMENT1);
    // Metric z from the fragment shader, as the float's bits: Mesa reads an
    // integer colour buffer back faster than a depth buffer, and nothing
    // needs linearising.
    attach(t.z, GL_R32UI, GL_COLOR_ATTACHMENT2);
    attach(t.depth, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("Renderer: framebuffer " + std::to_string(width) + " x " + std::to_string(height) +
                               " incomplete (status " + std::to_string(status) + ")");
    return t;
  }

  // Draws the scene into one view and reads back what `passes` asks for.
  void drawView(const Scene& scene, const Eigen::Isometry3d& X_WV, const View& view, const RenderPasses& passes,
                ViewPixels& out) {
    Target& t = target(view.width, view.height);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    const GLenum buffers[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(3, buffers);
    glViewport(0, 0, view.width, view.height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    if (options.cull_back_faces) {
      glEnable(GL_CULL_FACE);
      glFrontFace(GL_CW);  // the optical frame's y down mirrors the winding
    } else {
      glDisable(GL_CULL_FACE);
    }
    const GLfloat bg[4] = {options.background[0], options.background[1], options.background[2], 1};
    const GLuint zero[4] = {0, 0, 0, 0};
    const GLfloat one = 1;
    glClearBufferfv(GL_COLOR, 0, bg);
    glClearBufferuiv(GL_COLOR, 1, zero);
    glClearBufferuiv(GL_COLOR, 2, zero);  // the bits of 0.0f
    glClearBufferfv(GL_DEPTH, 0, &one);
    glUseProgram(program);

    // OpenCV pixel u covers [u - 0.5, u + 0.5]; GL's pixel i covers window
    // [i, i + 1]: window x = u + 0.5. Image row v lands on GL row v.
    const double n = options.near, f = options.far, W = view.width, H = view.height;
    Eigen::Matrix4f P = Eigen::Matrix4f::Zero();
    P(0, 0) = static_cast<float>(2 * view.fx / W);
    P(0, 2) = static_cast<float>((2 * view.cx + 1) / W - 1);
    P(1, 1) = static_cast<float>(2 * view.fy / H);
    P(1, 2) = static_cast<float>((2 * view.cy + 1) / H - 1);
    P(2, 2) = static_cast<float>((f + n) / (f - n));
    P(2, 3) = static_cast<float>(-2 * f * n / (f - n));
    P(3, 2) = 1;
    glUniformMatrix4fv(u_projection, 1, GL_FALSE, P.data());

    // Culling planes of the cropped frustum (through the optical centre).
    const double tx0 = (-0.5 - view.cx) / view.fx, tx1 = (W - 0.5 - view.cx) / view.fx;
    const double ty0 = (-0.5 - view.cy) / view.fy, ty1 = (H - 0.5 - view.cy) / view.fy;
    const Eigen::Vector3d planes[4] = {Eigen::Vector3d(1, 0, -tx0).normalized(),
                                       Eigen::Vector3d(-1, 0, tx1).normalized(),
                                       Eigen::Vector3d(0, 1, -ty0).normalized(),
                                       Eigen::Vector3d(0, -1, ty1).normalized()};
    const Eigen::Isometry3d X_VW = X_WV.inverse();
    auto draw = [&](const GpuMesh& g, const Eigen::Affine3d& X_VM, const SceneItem& item, double scale) {
      const Eigen::Vector3d c = X_VM * g.centre;
      const double r = g.radius * scale;
      if (c.z() + r < n || c.z() - r > f) return;
      for (const auto& p : planes)
        if (p.dot(c) < -r) return;
      const Eigen::Matrix4f MV = X_VM.matrix().cast<float>();
      glUniformMatrix4fv(u_model_view, 1, GL_FALSE, MV.data());
      glUniform1ui(u_segment, item.segment);
      glBindVertexArray(g.vao);
      for (std::size_t k = 0; k < g.parts.size(); ++k) {
        const twin::Rgba color = partColor(item, k);
        glUniform4f(u_color, color[0], color[1], color[2], color[3]);
        glDrawElements(GL_TRIANGLES, g.parts[k].count, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(g.parts[k].offset));
        stats.draws++;
        stats.triangles += g.parts[k].count / 3;
      }
    };
    for (const SceneItem& item : scene.items) {
      if (!item.visible) continue;
      const Eigen::Isometry3d X_VI = X_VW * item.X_WI;
      switch (item.shape) {
        case Shape::kMesh:
          draw(upload(item.mesh), Eigen::Affine3d(X_VI), item, 1.0);
          break;
        case Shape::kBox:
        case Shape::kSphere:
        case Shape::kCylinder: {
          const Eigen::Affine3d X_VM = X_VI * Eigen::Scaling(item.size.x(), item.size.y(), item.size.z());
          draw(upload(unitMesh(item.shape)), X_VM, item, item.size.maxCoeff());
          break;
        }
        case Shape::kCapsule: {
          const double rad = item.size.x(), half = item.size.z() / 2;
          draw(upload(unitMesh(Shape::kCylinder)), X_VI * Eigen::Scaling(rad, rad, item.size.z()), item,
               std::max(rad, item.size.z()));
          for (double side : {-1.0, 1.0})
            draw(upload(unitMesh(Shape::kSphere)),
                 X_VI * Eigen::Translation3d(0, 0, side * half) * Eigen::Scaling(rad, rad, rad), item, rad);
          break;
        }
      }
    }
    glBindVertexArray(0);
    stats.views++;

    const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (passes.color) {
      out.rgba.resize(pixels * 4);
      glReadBuffer(GL_COLOR_ATTACHMENT0);
      glReadPixels(0, 0, view.width, view.height, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
    }
    if (passes.segmentation) {
      out.segment.resize(pixels);
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      glReadPixels(0, 0, view.width, view.height, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out.segment.data());
    }
    if (passes.depth) {
      out.z.resize(pixels);
      glReadBuffer(GL_COLOR_ATTACHMENT2);
      static_assert(sizeof(float) == sizeof(GLuint));
      glReadPixels(0, 0, view.width, view.height, GL_RED_INTEGER, GL_UNSIGNED_INT, out.z.data());
    }
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) throw std::runtime_error("Renderer: GL error " + std::to_string(error));
  }
};

Renderer::Renderer(const EglContext& context, const RendererOptions& options)
    : impl_(std::make_unique<Impl>(context, options)) {
  if (!(options.near > 0 && options.far > options.near))
    throw std::invalid_argument("Renderer: need 0 < near < far, got near " + std::to_string(options.near) +
                                ", far " + std::to_string(options.far));
  if (!(options.oversample > 0)) throw std::invalid_argument("Renderer: oversample must be > 0");
  context.makeCurrent();
  GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glBindFragDataLocation(p, 0, "o_color");
  glBindFragDataLocation(p, 1, "o_segment");
  glBindFragDataLocation(p, 2, "o_z");
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("Renderer: shader program does not link: ") + log);
  }
  impl_->program = p;
  impl_->u_model_view = glGetUniformLocation(p, "u_model_view");
  impl_->u_projection = glGetUniformLocation(p, "u_projection");
  impl_->u_color = glGetUniformLocation(p, "u_color");
  impl_->u_segment = glGetUniformLocation(p, "u_segment");
}

Renderer::~Renderer() {
  try {
    impl_->context.makeCurrent();
  } catch (...) {
    return;  // no context: nothing can be freed
  }
  for (auto& [key, g] : impl_->meshes) impl_->release(g);
  for (auto& [key, t] : impl_->targets) {
    glDeleteFramebuffers(1, &t.fbo);
    const GLuint rbs[4] = {t.color, t.segment, t.z, t.depth};
    glDeleteRenderbuffers(4, rbs);
  }
  glDeleteProgram(impl_->program);
}

const RendererOptions& Renderer::options() const { return impl_->options; }
const RenderStats& Renderer::stats() const { return impl_->stats; }

void Renderer::releaseUnusedMeshes() {
  impl_->context.makeCurrent();
  for (auto it = impl_->meshes.begin(); it != impl_->meshes.end();) {
    if (it->second.source.use_count() == 1) {
      impl_->stats.meshes_uploaded--;
      impl_->stats.triangles_uploaded -= it->second.triangles;
      impl_->release(it->second);
      it = impl_->meshes.erase(it);
    } else {
      ++it;
    }
  }
}

RenderedFrame Renderer::render(const Scene& scene, const twin::CameraDesc& camera, const Eigen::Isometry3d& X_WC,
                               const RenderPasses& passes) {
  if (camera.width <= 0 || camera.height <= 0 || !(camera.fx > 0) || !(camera.fy > 0))
    throw std::invalid_argument("Renderer: camera '" + camera.name + "' needs a size and focal lengths > 0 (got " +
                                std::to_string(camera.width) + " x " + std::to_string(camera.height) + ", fx " +
                                std::to_string(camera.fx) + ", fy " + std::to_string(camera.fy) + ")");
  impl_->context.makeCurrent();
  RenderStats& stats = impl_->stats;
  stats.views = stats.draws = stats.triangles = 0;
  const bool fisheye = camera.model == twin::CameraModel::kFisheye;
  const int W = camera.width, H = camera.height;
  const std::size_t pixels = static_cast<std::size_t>(W) * H;
  RenderedFrame frame;
  if (passes.color) frame.color = {W, H, 3, std::vector<std::uint8_t>(pixels * 3, 0)};
  if (passes.depth)
    frame.depth = {W, H, fisheye ? DepthConvention::kRay : DepthConvention::kOpticalAxis,
                   std::vector<float>(pixels, 0.0f)};
  if (passes.segmentation) frame.segmentation = {W, H, std::vector<std::uint16_t>(pixels, 0)};

  ViewPixels px;
  if (!fisheye && !hasDistortion(camera)) {
    View view;
    view.fx = camera.fx;
    view.fy = camera.fy;
    view.cx = camera.cx;
    view.cy = camera.cy;
    view.width = W;
    view.height = H;
    impl_->drawView(scene, X_WC, view, passes, px);
    if (passes.color)
      for (std::size_t i = 0; i < pixels; ++i)
        for (int ch = 0; ch < 3; ++ch) frame.color.data[3 * i + ch] = px.rgba[4 * i + ch];
    if (passes.depth) frame.depth.data = std::move(px.z);
    if (passes.segmentation) frame.segmentation.data = std::move(px.segment);
    return frame;
  }

  const std::string key = cameraKey(camera, impl_->options.oversample);
  auto it = impl_->tables.find(key);
  if (it == impl_->tables.end()) it = impl_->tables.emplace(key, makeRemapTable(camera, impl_->options.oversample)).first;
  const RemapTable& table = it->second;
  // Depth's edge test reads the ids too.
  RenderPasses view_passes = passes;
  view_passes.segmentation = passes.segmentation || passes.depth;
  std::vector<ViewPixels> views(table.views.size());
  for (std::size_t k = 0; k < table.views.size(); ++k) {
    Eigen::Isometry3d X_CV = Eigen::Isometry3d::Identity();
    X_CV.linear() = table.views[k].R_CV;
    impl_->drawView(scene, X_WC * X_CV, table.views[k], view_passes, views[k]);
  }
  for (std::size_t i = 0; i < pixels; ++i) {
    const Sample& s = table.samples[i];
    if (s.view < 0) continue;
    const View& view = table.views[s.view];
    const ViewPixels& vp = views[s.view];
    const int x0 = static_cast<int>(std::floor(s.x)), y0 = static_cast<int>(std::floor(s.y));
    const float ax = s.x - x0, ay = s.y - y0;
    // The crop keeps (x0, y0) .. (x0 + 1, y0 + 1) inside the view.
    const std::size_t i00 = static_cast<std::size_t>(y0) * view.width + x0, i10 = i00 + 1,
                      i01 = i00 + view.width, i11 = i01 + 1;
    const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
    const std::size_t nearest = (ay < 0.5f ? (ax < 0.5f ? i00 : i10) : (ax < 0.5f ? i01 : i11));
    if (passes.color)
      for (int ch = 0; ch < 3; ++ch)
        frame.color.data[3 * i + ch] = static_cast<std::uint8_t>(std::lround(
            w00 * vp.rgba[4 * i00 + ch] + w10 * vp.rgba[4 * i10 + ch] + w01 * vp.rgba[4 * i01 + ch] +
            w11 * vp.rgba[4 * i11 + ch]));
    if (passes.segmentation) frame.segmentation.data[i] = vp.segment[nearest];
    if (passes.depth) {
      const float z00 = vp.z[i00], z10 = vp.z[i10], z01 = vp.z[i01], z11 = vp.z[i11];
      const float zmin = std::min({z00, z10, z01, z11}), zmax = std::max({z00, z10, z01, z11});
      const std::uint16_t id = vp.segment[i00];
      float z;
      // One surface: 1/z is linear across a plane's image, so it
      // interpolates exactly there; across edges, the nearest sample.
      if (zmin > 0 && zmax < 1.05f * zmin && vp.segment[i10] == id && vp.segment[i01] == id &&
          vp.segment[i11] == id)
        z = 1.0f / (w00 / z00 + w10 / z10 + w01 / z01 + w11 / z11);
      else
        z = vp.z[nearest];
      frame.depth.data[i] = z * s.depth_scale;
    }
  }
  return frame;
}

}  // namespace egotwin::render
