#include "sonopath/sim/scene_snapshot.hpp"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace sonopath::sim {

struct SceneSnapshot::Impl {
  const ClinicScene& scene;
  int width, height;
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> framebuffer;
  mjvScene scn;
  mjvOption opt;
  mjrContext con;

  Impl(const ClinicScene& s, int w, int h) : scene(s), width(w), height(h) {
    const mjModel* m = s.mujocoModel();
    if (w <= 0 || h <= 0 || w > m->vis.global.offwidth || h > m->vis.global.offheight)
      throw std::invalid_argument("snapshot: size must be within the scene's offscreen buffer");
    gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!gl) throw std::runtime_error("snapshot: cannot create an OSMesa context");
    framebuffer.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    if (!OSMesaMakeCurrent(gl, framebuffer.data(), GL_UNSIGNED_BYTE, w, h)) {
      OSMesaDestroyContext(gl);
      throw std::runtime_error("snapshot: cannot make the OSMesa context current");
    }
    mjv_defaultScene(&scn);
    mjv_defaultOption(&opt);
    mjr_defaultContext(&con);
    mjv_makeScene(m, &scn, 2000);
    mjr_makeContext(m, &con, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
  }
  ~Impl() {
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
    OSMesaDestroyContext(gl);
  }
};

SceneSnapshot::SceneSnapshot(const ClinicScene& scene, int width, int height)
    : impl_(std::make_unique<Impl>(scene, width, height)) {}

SceneSnapshot::~SceneSnapshot() = default;

cv::Mat SceneSnapshot::render(const SnapshotView& view) {
  auto& i = *impl_;
  OSMesaMakeCurrent(i.gl, i.framebuffer.data(), GL_UNSIGNED_BYTE, i.width, i.height);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  for (int k = 0; k < 3; ++k) cam.lookat[k] = view.look_at_m[k];
  cam.distance = view.distance_m;
  cam.azimuth = view.azimuth_deg;
  cam.elevation = view.elevation_deg;
  // The scene's data is posed (kinematics done); the renderer only reads it.
  mjv_updateScene(i.scene.mujocoModel(), i.scene.mujocoData(), &i.opt, nullptr, &cam, mjCAT_ALL, &i.scn);
  const mjrRect viewport = {0, 0, i.width, i.height};
  mjr_render(viewport, &i.scn, &i.con);
  cv::Mat rgb(i.height, i.width, CV_8UC3);
  mjr_readPixels(rgb.data, nullptr, viewport, &i.con);
  cv::Mat bgr;
  cv::flip(rgb, bgr, 0);  // OpenGL's first row is the bottom one
  cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace sonopath::sim
