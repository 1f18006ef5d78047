#include "openral_sim/scene_renderer.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "mujoco_handles.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_sim/offscreen_gl.hpp"

namespace openral::sim
{
namespace
{

struct SceneDeleter
{
  void operator()(mjvScene * s) const noexcept
  {
    mjv_freeScene(s);
    delete s;
  }
};
// Frees GL objects: the GL context must still be current (it outlives the renderer).
struct RenderContextDeleter
{
  void operator()(mjrContext * c) const noexcept
  {
    mjr_freeContext(c);
    delete c;
  }
};

}  // namespace

Pinhole pinhole_from_fovy(double fovy_deg, int width, int height) noexcept
{
  constexpr double kPi = 3.14159265358979323846;
  const double f = 0.5 * static_cast<double>(height) / std::tan(fovy_deg * kPi / 360.0);
  return {f, f, 0.5 * static_cast<double>(width), 0.5 * static_cast<double>(height)};
}

struct SceneRenderer::Impl
{
  detail::ModelPtr model;
  detail::DataPtr data;
  std::unique_ptr<mjrContext, RenderContextDeleter> context;
  std::unique_ptr<mjvScene, SceneDeleter> scene;
  mjvOption option{};
  std::vector<unsigned char> rgb_bottom_up;
  std::vector<float> depth_bottom_up;

  void draw(const double * qpos, const mjvCamera & cam, int w, int h, std::uint8_t * rgb,
            float * depth)
  {
    mjModel * m = model.get();
    mjData * d = data.get();
    std::copy(qpos, qpos + m->nq, d->qpos);
    // Positions, then what cameras and lights that track bodies need: no dynamics.
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_camlight(m, d);
    mjv_updateScene(m, d, &option, nullptr, const_cast<mjvCamera *>(&cam), mjCAT_ALL, scene.get());
    const mjrRect viewport{0, 0, w, h};
    mjr_render(viewport, scene.get(), context.get());
    mjr_readPixels(rgb_bottom_up.data(), depth ? depth_bottom_up.data() : nullptr, viewport,
                   context.get());
    const std::size_t row = static_cast<std::size_t>(w) * 3U;
    const std::size_t width = static_cast<std::size_t>(w);
    // GL's first row is the bottom one; depth comes as the depth buffer's [0, 1] and is made
    // linear in metres with the model's clip planes (as dm_control and robosuite do).
    const double extent = m->stat.extent;
    const double near = m->vis.map.znear * extent;
    const double far = m->vis.map.zfar * extent;
    for (int y = 0; y < h; ++y) {
      const std::size_t src = static_cast<std::size_t>(h - 1 - y);
      std::memcpy(rgb + static_cast<std::size_t>(y) * row, rgb_bottom_up.data() + src * row, row);
      if (depth == nullptr) continue;
      for (std::size_t x = 0; x < width; ++x) {
        const double z = depth_bottom_up[src * width + x];
        depth[static_cast<std::size_t>(y) * width + x] =
            static_cast<float>(near / (1.0 - z * (1.0 - near / far)));
      }
    }
  }
};

SceneRenderer::SceneRenderer(const std::filesystem::path & model_path, int max_width,
                             int max_height, const RenderQuality & quality)
    : impl_(std::make_unique<Impl>())
{
  Impl & r = *impl_;
  r.model = detail::load_model(model_path);
  mjModel * m = r.model.get();
  if (quality.shadow_size >= 0) m->vis.quality.shadowsize = quality.shadow_size;
  if (quality.multisamples >= 0) m->vis.quality.offsamples = quality.multisamples;
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, max_width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, max_height);
  r.data = detail::make_data(m, model_path);
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  if (home >= 0) mj_resetDataKeyframe(m, r.data.get(), home);

  r.context.reset(new mjrContext);
  mjr_defaultContext(r.context.get());
  mjr_makeContext(m, r.context.get(), mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, r.context.get());
  if (r.context->currentBuffer != mjFB_OFFSCREEN) {
    throw GlUnavailable("MuJoCo got no offscreen framebuffer from the GL context");
  }
  r.scene.reset(new mjvScene);
  mjv_defaultScene(r.scene.get());
  mjv_makeScene(m, r.scene.get(), 2000);
  mjv_defaultOption(&r.option);
  // The model draws the hand, the table and the kettle with their collision geoms (group 3,
  // hidden by MuJoCo's default); sites (grip_site, the handle site) are markers, not scenery.
  for (int g = 0; g < mjNGROUP; ++g) {
    r.option.geomgroup[g] = g <= 3 ? 1 : 0;
    r.option.sitegroup[g] = 0;
  }
  const std::size_t pixels = static_cast<std::size_t>(m->vis.global.offwidth) *
                             static_cast<std::size_t>(m->vis.global.offheight);
  r.rgb_bottom_up.resize(pixels * 3U);
  r.depth_bottom_up.resize(pixels);
}

SceneRenderer::~SceneRenderer() = default;

int SceneRenderer::camera_id(const std::string & name) const
{
  const int id = mj_name2id(impl_->model.get(), mjOBJ_CAMERA, name.c_str());
  if (id < 0) throw hal::ConfigError("the MuJoCo model has no camera named '" + name + "'");
  return id;
}

double SceneRenderer::camera_fovy_deg(int camera_id) const
{
  return impl_->model->cam_fovy[camera_id];
}

const mjModel_ & SceneRenderer::model() const noexcept { return *impl_->model; }

std::size_t SceneRenderer::qpos_size() const noexcept
{
  return static_cast<std::size_t>(impl_->model->nq);
}

void SceneRenderer::render(const double * qpos, int camera_id, int width, int height,
                           std::uint8_t * rgb, float * depth)
{
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = camera_id;
  impl_->draw(qpos, cam, width, height, rgb, depth);
}

void SceneRenderer::render(const double * qpos, const FreeView & view, int width, int height,
                           std::uint8_t * rgb, float * depth)
{
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = view.lookat[static_cast<std::size_t>(k)];
  cam.distance = view.distance;
  cam.azimuth = view.azimuth;
  cam.elevation = view.elevation;
  impl_->draw(qpos, cam, width, height, rgb, depth);
}

}  // namespace openral::sim
