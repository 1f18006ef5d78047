// The offscreen renderer on this machine's headless GL (EGL or OSMesa): a model camera's image is
// a real picture, depth is in metres, the free view works, a camera the model lacks is refused.

#include "openral_sim/scene_renderer.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "openral_hal/config_error.hpp"
#include "openral_sim/offscreen_gl.hpp"

namespace openral::sim
{
namespace
{

const char * const kModel = OPENRAL_SOURCE_DIR "/sim_backend/models/panda_mobile.xml";

std::size_t distinct_colours(const std::vector<std::uint8_t> & rgb)
{
  std::set<std::uint32_t> seen;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    seen.insert((std::uint32_t{rgb[i]} << 16U) | (std::uint32_t{rgb[i + 1]} << 8U) | rgb[i + 2]);
  }
  return seen.size();
}

class SceneRendererTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    gl_ = make_offscreen_gl("", 160, 120);
    renderer_ = std::make_unique<SceneRenderer>(kModel, 160, 120, RenderQuality{});
    const mjModel & m = renderer_->model();
    const int home = mj_name2id(&m, mjOBJ_KEY, "home");
    ASSERT_GE(home, 0);
    qpos_.assign(m.key_qpos + home * m.nq, m.key_qpos + (home + 1) * m.nq);
  }
  std::unique_ptr<OffscreenGl> gl_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::vector<double> qpos_;
};

TEST_F(SceneRendererTest, a_model_camera_renders_a_picture_with_depth_in_metres)
{
  const int cam = renderer_->camera_id("robot0_agentview_left");
  std::vector<std::uint8_t> rgb(160 * 120 * 3);
  std::vector<float> depth(160 * 120);
  renderer_->render(qpos_.data(), cam, 160, 120, rgb.data(), depth.data());
  EXPECT_GT(distinct_colours(rgb), 64u);
  // The table top is 0.95 m ahead of the base and ~1.3 m ahead of and 0.6 m below the camera.
  const float centre = depth[60 * 160 + 80];
  EXPECT_GT(centre, 0.8f);
  EXPECT_LT(centre, 3.0f);
  EXPECT_TRUE(std::all_of(depth.begin(), depth.end(), [](float d) { return d > 0 && std::isfinite(d); }));

  // The same state renders the same bytes; another state does not.
  std::vector<std::uint8_t> again(rgb.size());
  renderer_->render(qpos_.data(), cam, 160, 120, again.data(), nullptr);
  EXPECT_EQ(again, rgb);
  std::vector<double> moved = qpos_;
  moved[0] += 0.3;  // base_x
  renderer_->render(moved.data(), cam, 160, 120, again.data(), nullptr);
  EXPECT_NE(again, rgb);
}

TEST_F(SceneRendererTest, smaller_images_and_the_free_view)
{
  std::vector<std::uint8_t> rgb(64 * 48 * 3);
  renderer_->render(qpos_.data(), renderer_->camera_id("robot0_eye_in_hand"), 64, 48, rgb.data(),
                    nullptr);
  EXPECT_GT(distinct_colours(rgb), 8u);
  FreeView view;
  view.lookat = {0.8, 0.0, 0.7};
  view.distance = 2.0;
  renderer_->render(qpos_.data(), view, 64, 48, rgb.data(), nullptr);
  EXPECT_GT(distinct_colours(rgb), 16u);
}

TEST_F(SceneRendererTest, a_camera_the_model_lacks_is_a_configuration_error)
{
  EXPECT_THROW((void)renderer_->camera_id("robot0_nope"), hal::ConfigError);
  EXPECT_DOUBLE_EQ(renderer_->camera_fovy_deg(renderer_->camera_id("robot0_eye_in_hand")), 75.0);
  EXPECT_EQ(renderer_->qpos_size(), static_cast<std::size_t>(renderer_->model().nq));
}

TEST(Pinhole, focal_length_from_the_vertical_field_of_view)
{
  const Pinhole k = pinhole_from_fovy(90.0, 200, 100);
  EXPECT_NEAR(k.fy, 50.0, 1e-9);  // half the height over tan(45°)
  EXPECT_DOUBLE_EQ(k.fx, k.fy);
  EXPECT_DOUBLE_EQ(k.cx, 100.0);
  EXPECT_DOUBLE_EQ(k.cy, 50.0);
}

TEST(OffscreenGl, an_unknown_back_end_is_a_configuration_error)
{
  EXPECT_THROW((void)make_offscreen_gl("glx", 16, 16), hal::ConfigError);
}

}  // namespace
}  // namespace openral::sim
