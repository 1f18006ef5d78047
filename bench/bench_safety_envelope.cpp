// The joint envelope in numbers, MuJoCo backend at 20 Hz, through the public Backend
// API only, so the same file measures any version of the backend ("before" and "after").
//
// Reproduce:
//   cmake --build build -j2 --target bench_safety_envelope && ./build/bench/bench_safety_envelope
//   [ticks] [seeds]
//
// Velocities are the per-tick snapshot's, as joint_states publishes them; "ratio" = |qd| / the
// robot description's velocity limit, "past" = how far a joint went outside its declared range.
// The table goes to stdout, one JSON line a row to stderr (json_line.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "json_line.hpp"
#include "openral_hal/packer.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "openral_sim/scripted_pick.hpp"
#include "random_commands.hpp"

namespace
{

using openral::hal::EnvAction;
using openral::hal::Packer;
using openral::hal::RobotDescription;
using openral::hal::TickCommand;
using openral::sim::MujocoBackend;
using openral::sim::Snapshot;
constexpr std::int64_t k20Hz = 50'000'000;

struct Envelope
{
  double ratio{0.0};  ///< worst |qd| / limit
  double past{0.0};   ///< worst excursion outside [lower, upper]
  std::size_t ratio_joint{0};
  std::size_t past_joint{0};
  void add(const RobotDescription & d, const Snapshot & s, std::size_t first = 0,
           std::size_t last = 10)
  {
    for (std::size_t i = first; i <= last; ++i) {
      const double r = std::abs(s.velocity[i]) / d.joints[i].velocity;
      if (r > ratio) ratio = r, ratio_joint = i;
      const double p =
          std::max(d.joints[i].lower - s.position[i], s.position[i] - d.joints[i].upper);
      if (p > past) past = p, past_joint = i;
    }
  }
};

struct Rig
{
  const RobotDescription & d;
  Packer packer;
  MujocoBackend b;
  explicit Rig(const RobotDescription & desc) : d(desc), packer(desc.layout()), b(desc, "", k20Hz)
  {}
  Snapshot snap() const
  {
    Snapshot s;
    b.snapshot(s);
    return s;
  }
  void step(const TickCommand & c)
  {
    EnvAction a;
    packer.pack(c, a);
    if (b.step(a) != openral::sim::StepResult::kOk) {
      std::fprintf(stderr, "step not OK\n");
      std::exit(1);
    }
  }
};

/// `ticks` steps of `c`, the arm joints' worst into `e`.
void hold(Rig & r, const TickCommand & c, int ticks, Envelope & e)
{
  for (int t = 0; t < ticks; ++t) {
    r.step(c);
    e.add(r.d, r.snap(), 3, 9);
  }
}

Envelope joint_step(const RobotDescription & d, std::size_t joint, double offset)
{
  Rig r(d);
  TickCommand c;
  c.joints.arm = true;
  c.joints.q = r.snap().position;
  c.joints.q[joint] += offset;
  Envelope e;
  hold(r, c, 60, e);
  return e;
}

Envelope to_limits(const RobotDescription & d)
{
  Rig r(d);
  TickCommand c;
  c.joints.arm = true;
  Envelope e;
  for (const bool upper : {true, false}) {
    for (std::size_t i = 3; i < 10; ++i)
      c.joints.q[i] = upper ? d.joints[i].upper : d.joints[i].lower;
    hold(r, c, 80, e);
  }
  return e;
}

Envelope osc_held(const RobotDescription & d, const std::array<double, 6> & delta)
{
  Rig r(d);
  TickCommand c;
  c.cartesian.delta = delta;
  Envelope e;
  hold(r, c, 200, e);
  return e;
}

void osc_step_response(const RobotDescription & d)
{
  const char * names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  std::printf(
      "OSC step response (20 ticks of full delta from home): along axis / worst off-axis [m]\n ");
  openral::bench::JsonLine step_json;
  step_json.add("case", "OSC step response");
  for (int k = 0; k < 6; ++k) {
    Rig r(d);
    const Snapshot s0 = r.snap();
    TickCommand c;
    const int axis = k / 2;
    const double sign = k % 2 ? -1.0 : 1.0;
    c.cartesian.delta[static_cast<std::size_t>(axis)] = sign;
    for (int t = 0; t < 20; ++t) r.step(c);
    const Snapshot s1 = r.snap();
    double off = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (i != axis)
        off = std::max(off, std::abs(s1.ee_position[static_cast<std::size_t>(i)] -
                                     s0.ee_position[static_cast<std::size_t>(i)]));
    }
    const auto a = static_cast<std::size_t>(axis);
    std::printf(" %s %.3f/%.3f", names[k], sign * (s1.ee_position[a] - s0.ee_position[a]), off);
    step_json.add((std::string(names[k]) + "_along_m").c_str(),
                  sign * (s1.ee_position[a] - s0.ee_position[a]));
    step_json.add((std::string(names[k]) + "_off_axis_m").c_str(), off);
  }
  // Rise: ticks until 90 % of a 10 cm goal (two ticks of full delta, then hold).
  Rig r(d);
  const double z0 = r.snap().ee_position[2];
  TickCommand up;
  up.cartesian.delta[2] = 1.0;
  r.step(up);
  r.step(up);
  double peak = 0.0;
  for (int t = 0; t < 20; ++t) {
    r.step(TickCommand{});
    peak = std::max(peak, r.snap().ee_position[2] - z0);
  }
  std::printf("\n  2 ticks of +z then hold: peak rise %.4f m, settled %.4f m\n", peak,
              r.snap().ee_position[2] - z0);
  step_json.add("peak_rise_m", peak).add("settled_m", r.snap().ee_position[2] - z0).print();
}

void pick(const RobotDescription & d)
{
  Rig r(d);
  openral::sim::ScriptedPick script;
  const double table_z = r.snap().object_position[2];
  int ticks = 0;
  double min_hold = 1e9;
  while (script.phase() != openral::sim::PickPhase::kDone &&
         script.phase() != openral::sim::PickPhase::kFailed && ticks < 1500) {
    r.step(script.next(r.snap()));
    if (script.phase() == openral::sim::PickPhase::kHold)
      min_hold = std::min(min_hold, r.snap().object_position[2] - table_z);
    ++ticks;
  }
  const Snapshot e = r.snap();
  std::printf(
      "scripted pick: %s after %d ticks, lift %.3f m, min lift while holding %.3f m, opening %.4f "
      "m\n",
      openral::sim::pick_phase_name(script.phase()), ticks, e.object_position[2] - table_z,
      min_hold, e.gripper_opening);
  openral::bench::JsonLine()
      .add("case", "scripted pick")
      .add("phase", openral::sim::pick_phase_name(script.phase()))
      .add("ticks", ticks)
      .add("lift_m", e.object_position[2] - table_z)
      .add("min_hold_lift_m", min_hold)
      .add("opening_m", e.gripper_opening)
      .print();
}

/// Worst of one random-command run, per joint group.
struct RandomRun
{
  Envelope base;     ///< wire joints 0..2
  Envelope arm;      ///< 3..9
  Envelope gripper;  ///< 10, the opening
};

RandomRun random_commands(const RobotDescription & d, int ticks, std::uint64_t seed)
{
  Rig r(d);
  openral::bench::RandomCommands gen(d, seed);
  RandomRun run;
  for (int t = 0; t < ticks; ++t) {
    r.step(gen.next(r.snap()));
    const Snapshot s = r.snap();
    run.base.add(d, s, 0, 2);
    run.arm.add(d, s, 3, 9);
    run.gripper.add(d, s, 10, 10);
  }
  return run;
}

void print(const RobotDescription & d, const char * what, const Envelope & e)
{
  std::printf("%-44s peak %.2fx velocity limit (%s), %.4f rad past a limit (%s)\n", what, e.ratio,
              d.joints[e.ratio_joint].name.c_str(), e.past, d.joints[e.past_joint].name.c_str());
  openral::bench::JsonLine()
      .add("case", what)
      .add("ratio", e.ratio)
      .add("ratio_joint", d.joints[e.ratio_joint].name)
      .add("past", e.past)
      .add("past_joint", d.joints[e.past_joint].name)
      .print();
}

}  // namespace

int main(int argc, char ** argv)
{
  const int ticks = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10000;
  const int seeds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const auto d =
      RobotDescription::load(std::string(OPENRAL_SOURCE_DIR) + "/config/panda_mobile/robot.yaml");
  print(d, "joint1 step +1.0 rad (JOINT_POSITION)", joint_step(d, 3, 1.0));
  print(d, "joint1 step +2.5 rad", joint_step(d, 3, 2.5));
  print(d, "all arm joints to upper, then lower limits", to_limits(d));
  Envelope osc;
  for (const auto & delta :
       {std::array<double, 6>{1, 0, 0, 0, 0, 0}, std::array<double, 6>{0, 0, 1, 0, 0, 0},
        std::array<double, 6>{0, 0, -1, 0, 0, 0}, std::array<double, 6>{0, 1, 0, 0, 0, 0},
        std::array<double, 6>{0, 0, 0, 0, 0, 1}}) {
    const Envelope e = osc_held(d, delta);
    if (e.ratio > osc.ratio) osc.ratio = e.ratio, osc.ratio_joint = e.ratio_joint;
    if (e.past > osc.past) osc.past = e.past, osc.past_joint = e.past_joint;
  }
  print(d, "OSC delta held 10 s (+x, +z, -z, +y, +az)", osc);
  // The property: no joint over 1.05x its velocity limit, none outside its range.
  constexpr double kRatioFloor = 1.05;
  double worst_ratio = 0.0;
  double worst_past = 0.0;
  int failed = 0;
  std::printf(
      "random surfaces, %d ticks per seed: peak |qd| / limit (joint), worst excursion past a limit "
      "[rad, m]\n",
      ticks);
  for (int seed = 1; seed <= seeds; ++seed) {
    const RandomRun run = random_commands(d, ticks, static_cast<std::uint64_t>(seed));
    const double ratio = std::max({run.base.ratio, run.arm.ratio, run.gripper.ratio});
    const double past = std::max({run.base.past, run.arm.past, run.gripper.past});
    const bool ok = ratio <= kRatioFloor && past <= 0.0;
    failed += ok ? 0 : 1;
    worst_ratio = std::max(worst_ratio, ratio);
    worst_past = std::max(worst_past, past);
    std::printf("  seed %2d  arm %.3fx (%s)  base %.3fx (%s)  gripper %.3fx  past %.4f  %s\n", seed,
                run.arm.ratio, d.joints[run.arm.ratio_joint].name.c_str(), run.base.ratio,
                d.joints[run.base.ratio_joint].name.c_str(), run.gripper.ratio, past,
                ok ? "ok" : "FAIL");
    openral::bench::JsonLine()
        .add("case", "random surfaces")
        .add("seed", seed)
        .add("ticks", ticks)
        .add("arm_ratio", run.arm.ratio)
        .add("base_ratio", run.base.ratio)
        .add("gripper_ratio", run.gripper.ratio)
        .add("past", past)
        .add("ok", ok)
        .print();
  }
  std::printf(
      "%s: %d of %d seeds x %d ticks within %.2fx the velocity limits and inside the ranges "
      "(worst %.3fx, %.4f past)\n",
      failed == 0 ? "PASS" : "FAIL", seeds - failed, seeds, ticks, kRatioFloor, worst_ratio,
      worst_past);
  openral::bench::JsonLine()
      .add("case", "random surfaces, all seeds")
      .add("seeds", seeds)
      .add("passed", seeds - failed)
      .add("ratio_bound", kRatioFloor)
      .add("worst_ratio", worst_ratio)
      .add("worst_past", worst_past)
      .print();
  osc_step_response(d);
  pick(d);
  std::printf(
      "reproduce: cmake --build build -j2 --target bench_safety_envelope && "
      "./build/bench/bench_safety_envelope %d %d\n",
      ticks, seeds);
  return failed == 0 ? 0 : 1;
}
