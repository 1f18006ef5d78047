// Wall time of one MujocoBackend::step() at 20 Hz (25 substeps) and 500 Hz (1 substep) against
// the raw floor measured in the same run: the same number of bare mj_step calls on the same
// model (fresh mjData at the home keyframe) with zero control.
//
// The table goes to stdout, one JSON line per rate to stderr (json_line.hpp).
//
// Reproduce:
//   cmake -S . -B build-sim -G Ninja -DOPENRAL_STRICT=ON -DOPENRAL_BUILD_PYTHON=OFF
//   cmake --build build-sim -j2 --target bench_backend_step
//   ./build-sim/bench/bench_backend_step [rounds]
//
// The two are interleaved in rounds (backend block, floor block) so frequency scaling and
// neighbours hit both alike. The backend runs an OSC hold with a slowly varying delta, the
// gripper slot and a zero base twist: the default tick of the demo.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "json_line.hpp"
#include "openral_hal/packer.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_sim/mujoco_backend.hpp"

namespace
{

using Clock = std::chrono::steady_clock;

struct Stats
{
  double median_us{0.0};
  double p99_us{0.0};
};

Stats stats(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  return {at(0.5), at(0.99)};
}

struct ModelDeleter
{
  void operator()(mjModel * m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter
{
  void operator()(mjData * d) const noexcept { mj_deleteData(d); }
};

struct Result
{
  Stats backend;
  Stats floor;
  Stats floor_held;
};

Result measure(const openral::hal::RobotDescription & desc, std::int64_t period_ns, int rounds,
               int ticks_per_round)
{
  openral::sim::MujocoBackend backend(desc, "", period_ns);
  const int substeps = backend.substeps();
  const openral::hal::Packer packer(desc.layout());

  std::array<char, 1024> err{};
  std::unique_ptr<mjModel, ModelDeleter> m(
      mj_loadXML(desc.model_path.c_str(), nullptr, err.data(), static_cast<int>(err.size())));
  if (!m) {
    std::fprintf(stderr, "load failed: %s\n", err.data());
    std::exit(1);
  }
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  const int key = mj_name2id(m.get(), mjOBJ_KEY, "home");
  // Second reference: constant ctrl = the home pose's gravity torques (and the key's finger /
  // base ctrl), so the bare steps see the same contacts as the controlled arm instead of an
  // arm collapsing onto its joint limits.
  std::vector<mjtNum> held(static_cast<std::size_t>(m->nu), 0.0);
  mj_resetDataKeyframe(m.get(), d.get(), key);
  mj_forward(m.get(), d.get());
  for (int a = 0; a < m->nu; ++a) {
    held[static_cast<std::size_t>(a)] = d->ctrl[a];
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_gaintype[a] == mjGAIN_FIXED &&
        m->actuator_biastype[a] == mjBIAS_NONE) {
      held[static_cast<std::size_t>(a)] = d->qfrc_bias[m->jnt_dofadr[m->actuator_trnid[2 * a]]];
    }
  }

  std::vector<double> t_backend;
  std::vector<double> t_floor;
  std::vector<double> t_held;
  t_held.reserve(static_cast<std::size_t>(rounds * ticks_per_round));
  t_backend.reserve(static_cast<std::size_t>(rounds * ticks_per_round));
  t_floor.reserve(static_cast<std::size_t>(rounds * ticks_per_round));
  openral::hal::TickCommand cmd;
  cmd.gripper_commanded = true;
  cmd.gripper_opening = 0.08;
  openral::hal::EnvAction action;
  long tick = 0;
  for (int r = 0; r < rounds; ++r) {
    backend.reset();
    for (int i = 0; i < ticks_per_round; ++i, ++tick) {
      const double s = std::sin(0.05 * static_cast<double>(tick));
      cmd.cartesian.delta = {0.2 * s, 0.1 * s, -0.1 * s, 0.0, 0.0, 0.1 * s};
      packer.pack(cmd, action);
      const auto t0 = Clock::now();
      const auto res = backend.step(action);
      const auto t1 = Clock::now();
      if (res != openral::sim::StepResult::kOk) {
        std::fprintf(stderr, "step failed\n");
        std::exit(1);
      }
      if (r > 0 || i >= 10) {  // skip the first warm-up ticks
        t_backend.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }
    mj_resetDataKeyframe(m.get(), d.get(), key);
    mju_zero(d->ctrl, m->nu);
    for (int i = 0; i < ticks_per_round; ++i) {
      const auto t0 = Clock::now();
      for (int k = 0; k < substeps; ++k) {
        mj_step(m.get(), d.get());
      }
      const auto t1 = Clock::now();
      if (r > 0 || i >= 10) {
        t_floor.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }
    mj_resetDataKeyframe(m.get(), d.get(), key);
    for (int i = 0; i < ticks_per_round; ++i) {
      const auto t0 = Clock::now();
      for (int k = 0; k < substeps; ++k) {
        mju_copy(d->ctrl, held.data(), m->nu);
        mj_step(m.get(), d.get());
      }
      const auto t1 = Clock::now();
      if (r > 0 || i >= 10) {
        t_held.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }
  }
  return {stats(t_backend), stats(t_floor), stats(t_held)};
}

}  // namespace

int main(int argc, char ** argv)
{
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  const auto desc = openral::hal::RobotDescription::load(std::string(OPENRAL_SOURCE_DIR) +
                                                         "/config/panda_mobile/robot.yaml");
  std::printf("MuJoCo %s, model %s\n", mj_versionString(), desc.model_path.c_str());
  std::printf("%-7s %8s %6s | %9s %9s | %9s %9s %9s | %9s %9s %9s\n", "rate", "substeps", "ticks",
              "step med", "step p99", "floor med", "floor p99", "overhead", "held med", "held p99",
              "overhead");
  struct Case
  {
    const char * name;
    const char * key;  ///< the rate in the JSON line (run_all's key)
    std::int64_t period_ns;
    int substeps;
    int ticks_per_round;
  };
  for (const Case c :
       {Case{"20 Hz", "20Hz", 50'000'000, 25, 100}, Case{"500 Hz", "500Hz", 2'000'000, 1, 2500}}) {
    const Result r = measure(desc, c.period_ns, rounds, c.ticks_per_round);
    const double overhead = 100.0 * (r.backend.median_us - r.floor.median_us) / r.floor.median_us;
    const double overhead_held =
        100.0 * (r.backend.median_us - r.floor_held.median_us) / r.floor_held.median_us;
    std::printf("%-7s %8d %6d | %9.1f %9.1f | %9.1f %9.1f %8.1f%% | %9.1f %9.1f %8.1f%%\n", c.name,
                c.substeps, rounds * c.ticks_per_round, r.backend.median_us, r.backend.p99_us,
                r.floor.median_us, r.floor.p99_us, overhead, r.floor_held.median_us,
                r.floor_held.p99_us, overhead_held);
    openral::bench::JsonLine()
        .add("rate", c.key)
        .add("substeps", c.substeps)
        .add("ticks", rounds * c.ticks_per_round)
        .add("step_med_us", r.backend.median_us)
        .add("step_p99_us", r.backend.p99_us)
        .add("floor_med_us", r.floor.median_us)
        .add("floor_p99_us", r.floor.p99_us)
        .add("overhead_pct", overhead)
        .add("held_med_us", r.floor_held.median_us)
        .add("held_p99_us", r.floor_held.p99_us)
        .add("overhead_held_pct", overhead_held)
        .print();
  }
  std::printf(
      "times in microseconds per tick; floor = bare mj_step x substeps, zero ctrl (the arm "
      "collapses);\n"
      "held = bare mj_step with constant home gravity ctrl (same contacts as the controlled arm);\n"
      "overhead = (median step - median floor) / median floor; target <= 15%%\n");
  std::printf(
      "reproduce: cmake --build build-sim -j2 --target bench_backend_step && "
      "./build-sim/bench/bench_backend_step %d\n",
      rounds);
  return 0;
}
