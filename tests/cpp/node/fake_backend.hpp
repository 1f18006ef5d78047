#ifndef OPENRAL_TESTS__FAKE_BACKEND_HPP_
#define OPENRAL_TESTS__FAKE_BACKEND_HPP_

// A Backend for tests about the HAL logic only (what the tick hands over, how it accounts for
// results); physics results always come from the real backends.

#include <vector>

#include "openral_sim/backend.hpp"

namespace openral::hal::testing
{

class FakeBackend final : public sim::Backend
{
public:
  explicit FakeBackend(std::int64_t period_ns) : period_ns_(period_ns) {}

  sim::StepResult step(const EnvAction & action) noexcept override
  {
    actions.push_back(action);  // test-only: allocation is fine here
    snap_.ticks++;
    snap_.physics_steps++;
    snap_.sim_time_ns += period_ns_;
    return results.empty() ? sim::StepResult::kOk : results[(snap_.ticks - 1) % results.size()];
  }
  bool can_reset() const noexcept override { return resettable; }
  bool reset(const sim::InitialState & state) noexcept override
  {
    if (!resettable) return false;
    resets.push_back(state);  // test-only: allocation is fine here
    snap_.position[0] = state.base_pose[0];
    return true;
  }
  void snapshot(sim::Snapshot & out) const noexcept override { out = snap_; }
  std::int64_t period_ns() const noexcept override { return period_ns_; }
  const char * name() const noexcept override { return "fake"; }

  std::vector<EnvAction> actions;         ///< every action step() received
  std::vector<sim::StepResult> results;   ///< cycled through; empty = always kOk
  std::vector<sim::InitialState> resets;  ///< every state reset() was given
  bool resettable{true};                  ///< false: a backend without episodes

private:
  std::int64_t period_ns_;
  sim::Snapshot snap_{};
};

}  // namespace openral::hal::testing

#endif  // OPENRAL_TESTS__FAKE_BACKEND_HPP_
