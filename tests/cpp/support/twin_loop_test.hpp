#ifndef OPENRAL_HAL__TESTS__TWIN_LOOP_TEST_HPP_
#define OPENRAL_HAL__TESTS__TWIN_LOOP_TEST_HPP_

// A test fixture with a TickLoop on the digital twin of the shipped description (20 Hz) and its
// channels, for the tests of the tick loop, lockstep and command sources.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>

#include "hal_fixtures.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_sim/digital_twin.hpp"

namespace openral::hal::testing
{

inline constexpr std::int64_t kTwinLoopPeriod = 50000000;  // 20 Hz

class TwinLoopTest : public ::testing::Test
{
protected:
  explicit TwinLoopTest(AccumulatorConfig config = {}) : config_(config) {}

  RobotDescription description_ = shipped_description();
  std::unique_ptr<Channels> channels_ = std::make_unique<Channels>();
  std::unique_ptr<sim::Backend> backend_ =
      std::make_unique<sim::DigitalTwin>(description_, "", kTwinLoopPeriod);
  AccumulatorConfig config_;
  std::unique_ptr<TickLoop> loop_ =
      std::make_unique<TickLoop>(*backend_, description_.layout(), config_, *channels_);
  std::atomic<bool> stop_{false};
};

}  // namespace openral::hal::testing

#endif  // OPENRAL_HAL__TESTS__TWIN_LOOP_TEST_HPP_
