#define GL_GLEXT_PROTOTYPES 1
#include "tests/bench/bare_gl.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "tests/bench/bench_support.h"
#include "twin/kinematics.h"

namespace egotwin::bench {
namespace {

const char* kVertex = R"(#version 330 core
uniform mat4 clip_from_world;
layout(location = 0) in vec3 p_world;
void main() { gl_Position = clip_from_world * vec4(p_world, 1.0); }
)";
const char* kFragment = R"(#version 330 core
out vec4 colour;
void main() { colour = vec4(0.7, 0.7, 0.7, 1.0); }
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) throw std::runtime_error("bare GL: shader did not compile");
  return s;
}

// OpenCV's pinhole (x right, y down, z forward; fx, fy, cx, cy in px) as GL clip coordinates.
Eigen::Matrix4f clipFromCamera(const twin::CameraDesc& c, double near, double far) {
  Eigen::Matrix4f P = Eigen::Matrix4f::Zero();
  P(0, 0) = 2 * c.fx / c.width;
  P(0, 2) = 2 * c.cx / c.width - 1;
  P(1, 1) = -2 * c.fy / c.height;
  P(1, 2) = 1 - 2 * c.cy / c.height;
  P(2, 2) = (far + near) / (far - near);
  P(2, 3) = -2 * far * near / (far - near);
  P(3, 2) = 1;
  return P;
}

}  // namespace

BareGlFigures bareGl(const render::EglContext& context, const twin::RobotModel& model,
                     const twin::CameraDesc& camera, const Eigen::Isometry3d& X_WC, int frames) {
  context.makeCurrent();
  twin::KinematicsData data(model);
  twin::forwardKinematics(model, model.neutralConfiguration(), data);
  std::vector<float> vertices;
  for (std::size_t l = 0; l < model.link_name.size(); ++l)
    for (const twin::Geometry& g : model.link_visuals[l]) {
      if (!g.mesh) continue;
      const Eigen::Isometry3d X_WG = data.X_WL[l] * g.X_LG;
      for (const twin::MeshPart& part : g.mesh->parts)
        for (std::uint32_t i : part.indices) {
          const Eigen::Vector3d p = X_WG * part.vertices[i].cast<double>();
          vertices.insert(vertices.end(), {float(p.x()), float(p.y()), float(p.z())});
        }
    }
  const int w = camera.width, h = camera.height;
  GLuint fbo, colour, depth, vao, vbo;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &colour);
  glBindRenderbuffer(GL_RENDERBUFFER, colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  const GLuint program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertex), fs = compile(GL_FRAGMENT_SHADER, kFragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glUseProgram(program);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(float), vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  const Eigen::Matrix4f M = clipFromCamera(camera, 0.01, 20.0) * X_WC.inverse().matrix().cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(program, "clip_from_world"), 1, GL_FALSE, M.data());  // column-major
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * h * 4);
  const GLsizei count = static_cast<GLsizei>(vertices.size() / 3);
  auto frame = [&] {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLES, 0, count);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  };
  frame();  // warm-up: the upload and the driver's first draw
  const auto start = Clock::now();
  for (int k = 0; k < frames; ++k) frame();
  const double seconds = elapsedUs(start) * 1e-6;
  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  glDeleteRenderbuffers(1, &colour);
  glDeleteRenderbuffers(1, &depth);
  glDeleteFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return {frames / seconds, static_cast<std::size_t>(count / 3)};
}

}  // namespace egotwin::bench
