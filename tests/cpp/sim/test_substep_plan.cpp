#include "substep_plan.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "openral_hal/config_error.hpp"

namespace openral::sim::detail
{
namespace
{

constexpr double kDt = 0.002;  // the shipped MJCF's timestep

TEST(SubstepPlan, whole_multiples_keep_the_models_timestep_exactly)
{
  for (const auto & [period, count] : {std::pair<std::int64_t, int>{50'000'000, 25},
                                       {10'000'000, 5},
                                       {2'000'000, 1},
                                       {4'000'000, 2},
                                       {100'000'000, 50},
                                       {40'000'000, 20}}) {
    const SubstepPlan p = plan_substeps(period, kDt);
    EXPECT_EQ(p.count, count) << period;
    EXPECT_EQ(p.substep_s, kDt) << period;  // bit for bit: robosuite's physics unchanged
    EXPECT_EQ(p.model_timestep_s, kDt);
  }
}

TEST(SubstepPlan, other_periods_take_ceil_substeps_that_sum_to_the_period)
{
  struct Case
  {
    std::int64_t period_ns;
    int count;
  };
  for (const Case c :
       {Case{33'333'333, 17}, Case{16'666'667, 9}, Case{1'000'000, 1}, Case{8'000'000, 4},
        Case{5'000'000, 3}, Case{25'000'000, 13}, Case{3'000'000, 2}}) {
    const SubstepPlan p = plan_substeps(c.period_ns, kDt);
    EXPECT_EQ(p.count, c.count) << c.period_ns;
    EXPECT_LE(p.substep_s, kDt) << c.period_ns;  // never longer, so never less stable
    EXPECT_NEAR(p.substep_s * p.count, static_cast<double>(c.period_ns) * 1e-9, 1e-15);
    // The fewest such substeps: one less would be longer than the model's.
    if (p.count > 1) {
      EXPECT_GT(static_cast<double>(c.period_ns) * 1e-9 / (p.count - 1), kDt);
    }
  }
}

TEST(SubstepPlan, refuses_what_has_no_plan)
{
  EXPECT_THROW((void)plan_substeps(0, kDt), hal::ConfigError);
  EXPECT_THROW((void)plan_substeps(-5, kDt), hal::ConfigError);
  EXPECT_THROW((void)plan_substeps(50'000'000, 0.0), hal::ConfigError);
  EXPECT_THROW((void)plan_substeps(50'000'000, -0.002), hal::ConfigError);
}

}  // namespace
}  // namespace openral::sim::detail
