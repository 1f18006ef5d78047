// MuJoCo backend: construction errors, time keeping, snapshot contents, bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim
{
namespace
{

using testing::ActionMaker;
using testing::k20Hz;
using testing::k500Hz;
using testing::snap;

TEST(MujocoBackend, loads_the_shipped_model_at_20_and_500_hz)
{
  const auto d = testing::description();
  MujocoBackend b20(d, "", k20Hz);
  EXPECT_EQ(b20.substeps(), 25);
  EXPECT_EQ(b20.period_ns(), k20Hz);
  EXPECT_STREQ(b20.name(), "mujoco");
  MujocoBackend b500(d, "", k500Hz);
  EXPECT_EQ(b500.substeps(), 1);
}

TEST(MujocoBackend, a_period_off_the_timestep_grid_runs_shorter_substeps_that_sum_to_it)
{
  const auto d = testing::description();
  MujocoBackend b30(d, "", 33'333'333);  // 30 Hz
  EXPECT_EQ(b30.substeps(), 17);
  EXPECT_LT(b30.substep_s(), b30.model_timestep_s());
  EXPECT_NEAR(b30.substep_s() * 17, 0.033333333, 1e-15);
  MujocoBackend b1000(d, "", 1'000'000);  // faster than the model's 2 ms
  EXPECT_EQ(b1000.substeps(), 1);
  EXPECT_DOUBLE_EQ(b1000.substep_s(), 0.001);
  MujocoBackend b20(d, "", k20Hz);
  EXPECT_EQ(b20.substep_s(), b20.model_timestep_s());
}

TEST(MujocoBackend, sim_time_is_exactly_ticks_times_period_whatever_was_commanded)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  for (const std::int64_t period :
       {k20Hz, k500Hz, std::int64_t{33'333'333}, std::int64_t{1'000'000}}) {
    MujocoBackend b(d, "", period);
    hal::EnvAction bad = make.idle();
    bad.size = 3;
    for (int i = 0; i < 137; ++i) {
      const double s = std::sin(0.1 * i);
      hal::EnvAction a = make.delta({s, -s, 0.5 * s, 0.2 * s, 0.0, -0.3 * s});
      (void)b.step(i % 17 == 5 ? bad : (i % 3 == 0 ? make.twist(0.2 * s, 0.0, 0.3) : a));
    }
    const Snapshot s = snap(b);
    EXPECT_EQ(s.ticks, 137u);
    EXPECT_EQ(s.physics_steps, 137u);
    EXPECT_EQ(s.sim_time_ns, 137 * period);
    // MuJoCo's own clock agrees: substeps summing to the period ran per tick, refused actions
    // included.
    EXPECT_NEAR(b.mujoco_time(), 137 * static_cast<double>(period) * 1e-9, 1e-9);
  }
}

TEST(MujocoBackend, snapshot_starts_at_home_with_the_object_on_the_table)
{
  const auto d = testing::description();
  MujocoBackend b(d, "", k20Hz);
  const Snapshot s = snap(b);
  EXPECT_EQ(s.sim_time_ns, 0);
  const std::array<double, 11> home{0, 0,        0,        0,   -M_PI / 4, 0, -3 * M_PI / 4,
                                    0, M_PI / 2, M_PI / 4, 0.08};
  for (std::size_t i = 0; i < home.size(); ++i) {
    EXPECT_NEAR(s.position[i], home[i], 1e-6) << d.joints[i].name;
  }
  EXPECT_NEAR(s.gripper_opening, 0.08, 1e-9);
  EXPECT_TRUE(s.has_object);
  EXPECT_NEAR(s.object_position[0], 0.95, 1e-6);
  EXPECT_NEAR(s.object_position[2], 0.60, 1e-3);
  // Grasp point in the ready pose: ~0.31 m ahead of and ~0.49 m above panda_link0, pointing down.
  EXPECT_NEAR(s.ee_position[0], 0.407, 2e-3);
  EXPECT_NEAR(s.ee_position[1], 0.0, 1e-6);
  EXPECT_NEAR(s.ee_position[2], 0.887, 2e-3);
}

TEST(MujocoBackend, a_period_that_is_not_positive_is_a_config_error_naming_it)
{
  const auto d = testing::description();
  EXPECT_NO_THROW(MujocoBackend(d, "", 3'000'001));  // off the grid: 2 substeps of 1.5 ms
  EXPECT_THROW(MujocoBackend(d, "", 0), hal::ConfigError);
  EXPECT_THROW(MujocoBackend(d, "", -k20Hz), hal::ConfigError);
  try {
    MujocoBackend b(d, "", -k20Hz);
    FAIL();
  } catch (const hal::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("-50000000"), std::string::npos) << e.what();
  }
}

/// What the ConfigError of a backend on the model file `path` says ("" if none is thrown).
std::string model_error(const std::filesystem::path & path)
{
  auto d = testing::description();
  d.model_path = path;
  try {
    MujocoBackend b(d, "", k20Hz);
  } catch (const hal::ConfigError & e) {
    return e.what();
  }
  return "";
}

/// `xml` written to a file of the temp directory named `name`.
std::filesystem::path model_file(const char * name, const std::string & xml)
{
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << xml;
  return path;
}

TEST(MujocoBackend, missing_model_file_error_names_the_path)
{
  const std::string what = model_error("/nonexistent/dir/panda_mobile.xml");
  EXPECT_NE(what.find("/nonexistent/dir/panda_mobile.xml"), std::string::npos) << what;
}

TEST(MujocoBackend, broken_model_file_error_names_the_path_and_mujocos_error)
{
  const auto path =
      model_file("openral_broken_model.xml",
                 "<mujoco><worldbody><body><geom type=\"sphere\" size=\"0.1\"></body></worldbody>");
  const std::string what = model_error(path);
  EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  EXPECT_NE(what.find("XML"), std::string::npos) << what;  // MuJoCo's parser message
  std::filesystem::remove(path);
}

TEST(MujocoBackend, model_without_the_described_joints_is_a_config_error)
{
  const auto path = model_file("openral_empty_model.xml",
                               "<mujoco><worldbody><body><joint name=\"base_x\" type=\"slide\"/>"
                               "<geom type=\"sphere\" size=\"0.1\"/></body></worldbody></mujoco>");
  const std::string what = model_error(path);
  EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  EXPECT_NE(what.find("base_x"), std::string::npos) << what;  // has no actuator
  std::filesystem::remove(path);
}

TEST(MujocoBackend, wrong_size_action_is_refused_and_the_world_holds)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  const Snapshot before = snap(b);
  hal::EnvAction a = make.idle();
  a.size = 12;  // the PandaOmron width on an ADR-layout backend
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(b.step(a), StepResult::kRejectedAction);
  }
  const Snapshot after = snap(b);
  EXPECT_TRUE(testing::all_finite(after));
  EXPECT_EQ(after.sim_time_ns, 10 * k20Hz);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(after.ee_position[static_cast<std::size_t>(i)],
                before.ee_position[static_cast<std::size_t>(i)], 2e-3);
  }
  EXPECT_EQ(b.step(make.idle()), StepResult::kOk);
}

TEST(MujocoBackend, nan_in_slots_or_joint_targets_is_refused_without_poisoning_the_sim)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  // A +x motion in force, then NaNs: the previous commands (and goal) stay, nothing goes NaN.
  ASSERT_TRUE(testing::run(b, make.delta({0.5, 0, 0, 0, 0, 0}), 2));
  hal::EnvAction nan_slot = make.idle();
  nan_slot.values[4] = std::numeric_limits<double>::quiet_NaN();
  hal::EnvAction inf_slot = make.idle();
  inf_slot.values[0] = std::numeric_limits<double>::infinity();
  hal::EnvAction nan_joint = make.idle();
  nan_joint.joints.arm = true;
  nan_joint.joints.q[5] = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(b.step(nan_slot), StepResult::kRejectedAction);
    EXPECT_EQ(b.step(inf_slot), StepResult::kRejectedAction);
    EXPECT_EQ(b.step(nan_joint), StepResult::kRejectedAction);
  }
  const Snapshot s = snap(b);
  EXPECT_TRUE(testing::all_finite(s));
  EXPECT_EQ(s.ticks, 17u);
  // Still controllable afterwards.
  const Snapshot s0 = snap(b);
  ASSERT_TRUE(testing::run(b, make.delta({0, 0, 1, 0, 0, 0}), 10));
  EXPECT_GT(snap(b).ee_position[2] - s0.ee_position[2], 0.05);
}

TEST(MujocoBackend, robosuite_panda_omron_layout_drives_the_same_controllers)
{
  const auto d = testing::description();
  const ActionMaker make(d, "robosuite_panda_omron");
  MujocoBackend b(d, "robosuite_panda_omron", k20Hz);
  const Snapshot s0 = snap(b);
  ASSERT_TRUE(testing::run(b, make.delta({1, 0, 0, 0, 0, 0}), 10));
  EXPECT_GT(snap(b).ee_position[0] - s0.ee_position[0], 0.07);
  ASSERT_TRUE(testing::run(b, make.gripper(0.0), 10));
  EXPECT_LT(snap(b).gripper_opening, 0.005);
  ASSERT_TRUE(testing::run(b, make.twist(0.3, 0, 0), 20));
  EXPECT_NEAR(snap(b).base_pose[0], 0.3, 0.03);
}

TEST(MujocoBackend, reset_returns_to_home_and_time_zero)
{
  const auto d = testing::description();
  const ActionMaker make(d);
  MujocoBackend b(d, "", k20Hz);
  const Snapshot home = snap(b);
  ASSERT_TRUE(testing::run(b, make.twist(0.5, 0, 0.5), 10));
  b.reset();
  const Snapshot s = snap(b);
  EXPECT_EQ(s.sim_time_ns, 0);
  EXPECT_EQ(s.ticks, 0u);
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.position[i], home.position[i]);
  }
}

TEST(MujocoBackend, diverging_physics_is_rolled_back_to_the_last_good_state)
{
  // A copy of the shipped model with an absurd explicit base velocity gain: Euler blows up.
  const auto d0 = testing::description();
  std::ifstream in(d0.model_path);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "kv=\"1500\" forcelimited=\"true\" forcerange=\"-1500 1500\"";
  const auto at = xml.find(from);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, from.size(), "kv=\"1e12\"");
  const auto path = model_file("openral_unstable_model.xml", xml);
  auto d = d0;
  d.model_path = path;
  const testing::ActionMaker make(d);
  MujocoBackend b(d, "", testing::k20Hz);
  const Snapshot good = testing::snap(b);  // home: the last good state
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(b.step(make.twist(0.5, 0.0, 0.0)), StepResult::kDiverged);
    const Snapshot after = testing::snap(b);
    EXPECT_TRUE(testing::all_finite(after));
    EXPECT_EQ(after.sim_time_ns, i * testing::k20Hz);
    for (std::size_t k = 0; k < after.position.size(); ++k) {
      EXPECT_DOUBLE_EQ(after.position[k], good.position[k]) << k;
    }
  }
  EXPECT_EQ(b.divergences(), 3u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace openral::sim
