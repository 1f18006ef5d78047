#ifndef OPENRAL_TESTS__BACKEND_AT_20HZ_HPP_
#define OPENRAL_TESTS__BACKEND_AT_20HZ_HPP_

// The start the servo tests share: the shipped robot on a MuJoCo backend at 20 Hz, commanded
// through its default layout. A suite uses it as `using <Suite> = testing::BackendAt20Hz;` and
// TEST_F(<Suite>, ...).

#include <gtest/gtest.h>

#include "openral_sim/mujoco_backend.hpp"
#include "sim_test_util.hpp"

namespace openral::sim::testing
{

class BackendAt20Hz : public ::testing::Test
{
protected:
  const hal::RobotDescription d = description();
  const ActionMaker make{d};
  MujocoBackend b{d, "", k20Hz};
};

}  // namespace openral::sim::testing

#endif  // OPENRAL_TESTS__BACKEND_AT_20HZ_HPP_
