#ifndef OPENRAL_BENCH__RANDOM_COMMANDS_HPP_
#define OPENRAL_BENCH__RANDOM_COMMANDS_HPP_

// Random valid tick commands that switch surfaces, for the joint-envelope property test
// (tests/cpp/sim/test_joint_envelope.cpp) and bench/bench_safety_envelope.cpp: segments of 1..40
// ticks, each one surface (7-wide / 10-wide joint targets, at or near the declared limits, a
// full-scale OSC delta, a base twist, gripper moves, idle), half of them re-drawn every tick.
// Every value is inside what the decoder accepts, so nothing here is a malformed command, and
// the hand stays clear of the table and the kettle (free_space.hpp says why).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "free_space.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_hal/tick_command.hpp"
#include "openral_sim/backend.hpp"

namespace openral::bench
{

class RandomCommands
{
public:
  RandomCommands(const hal::RobotDescription & d, std::uint64_t seed) : d_(d), rng_(seed), free_(d)
  {
    for (std::size_t i = 0; i < hal::kJointCount; ++i) speed_[i] = 0.9 * d.joints[i].velocity;
  }

  /// The next tick's command, after the state `s` the last one left.
  hal::TickCommand next(const sim::Snapshot & s)
  {
    const std::array<double, 3> hand = in_base_frame(s);
    if (!have_home_) {
      home_ = hand;
      have_home_ = true;
    }
    if (left_ == 0) {
      left_ = 1 + static_cast<int>(rng_() % 40);
      surface_ = static_cast<int>(rng_() % 6);
      jitter_ = rng_() % 2 == 0;
      draw(s);
    } else if (jitter_) {
      draw(s);
    }
    --left_;
    hal::TickCommand out = cmd_;
    if (!free_.now_clear(s)) {  // the base drifted or the OSC went too close: back off upwards
      out.base_twist = {};
      if (!out.joints.arm) out.cartesian.delta = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
      return out;
    }
    // An OSC delta that would take the hand out of the free workspace in front of the robot
    // (into the table, the floor or its own base) turns back: contact impulses are physics, not
    // a command the envelope can shape.
    for (std::size_t k = 0; k < 3 && !cmd_.joints.arm; ++k) {
      const double off = hand[k] - home_[k];
      if (std::abs(off) > kBox[k]) {
        out.cartesian.delta[k] = off > 0 ? -1.0 : 1.0;
      }
    }
    return out;
  }

private:
  /// The hand's position relative to the base, in the base (= OSC delta) frame [m].
  static std::array<double, 3> in_base_frame(const sim::Snapshot & s)
  {
    const double dx = s.ee_position[0] - s.base_pose[0];
    const double dy = s.ee_position[1] - s.base_pose[1];
    const double c = std::cos(s.base_pose[2]);
    const double n = std::sin(s.base_pose[2]);
    return {c * dx + n * dy, -n * dx + c * dy, s.ee_position[2]};
  }

  static constexpr double kReady[7] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};  ///< [rad]
  static constexpr double kBox[3] = {0.25, 0.25, 0.2};  ///< hand excursion from its start [m]

  double uniform(double lo, double hi)
  {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  /// A 7-wide (surface 0) or 10-wide (surface 1) joint target into `t`.
  void draw_joints(hal::JointTarget & t, const sim::Snapshot & s)
  {
    t.arm = true;
    t.base = surface_ == 1;
    if (!t.base) {
      for (std::size_t i = 0; i < 3; ++i) t.q[i] = s.position[i];  // the path check's base
    }
    for (std::size_t i = surface_ == 1 ? 0 : 3; i < 10; ++i) {
      const auto & j = d_.joints[i];
      // Joints 1, 5, 7 anywhere in their range; the others within 1.2 rad of the ready
      // pose, so the arm is not commanded through its own base or the table: contact
      // impulses are physics, not a command the envelope can shape.
      const bool free_joint = i == 3 || i == 7 || i == 9;
      const double lo = i < 3        ? -0.5
                        : free_joint ? j.lower
                                     : std::max(j.lower, kReady[i - 3] - 1.2);
      const double hi = i < 3 ? 0.5 : free_joint ? j.upper : std::min(j.upper, kReady[i - 3] + 1.2);
      t.q[i] = rng_() % 4 == 0 ? (rng_() % 2 ? lo : hi) : uniform(lo, hi);
    }
  }

  void draw(const sim::Snapshot & s)
  {
    const bool keep_gripper = cmd_.gripper_commanded;
    const double opening = cmd_.gripper_opening;
    const hal::JointTarget joints = cmd_.joints;
    cmd_ = hal::TickCommand{};
    cmd_.gripper_commanded = keep_gripper;
    cmd_.gripper_opening = opening;
    cmd_.joints = joints;  // joint targets hold until another surface takes the arm
    switch (surface_) {
      case 0:  // 7-wide joint targets, often at a limit
      case 1:  // 10-wide: base pose too
        for (int attempt = 0; attempt < 8; ++attempt) {
          hal::JointTarget j = joints;
          draw_joints(j, s);
          if (free_.path_clear(s, j.q, speed_)) {
            cmd_.joints = j;
            return;
          }
        }
        if (joints.arm && !free_.path_clear(s, joints.q, speed_)) {
          cmd_.joints.q = s.position;  // nothing clear: the arm holds where it is
          cmd_.joints.base = false;
        }
        break;
      case 2:  // OSC delta, often full scale
        cmd_.joints.arm = false;
        for (double & v : cmd_.cartesian.delta) {
          v = rng_() % 3 == 0 ? (rng_() % 2 ? 1.0 : -1.0) : uniform(-1.0, 1.0);
        }
        break;
      case 3:  // base twist
        cmd_.joints.base = false;
        cmd_.base_twist.twist = {uniform(-d_.max_linear_speed, d_.max_linear_speed),
                                 uniform(-d_.max_linear_speed, d_.max_linear_speed),
                                 0.0,
                                 0.0,
                                 0.0,
                                 uniform(-d_.max_angular_speed, d_.max_angular_speed)};
        break;
      case 4:  // gripper
        cmd_.gripper_commanded = true;
        cmd_.gripper_opening = rng_() % 2 ? uniform(0.0, 0.08) : (rng_() % 2 ? 0.0 : 0.08);
        break;
      default:  // idle: OSC holds or joint targets hold
        break;
    }
  }

  const hal::RobotDescription & d_;
  std::mt19937_64 rng_;
  hal::TickCommand cmd_{};
  std::array<double, 3> home_{};
  bool have_home_{false};
  int left_{0};
  int surface_{0};
  bool jitter_{false};
  FreeSpace free_;
  std::array<double, hal::kJointCount> speed_{};  ///< the limiter's caps [rad/s, m/s]
};

}  // namespace openral::bench

#endif  // OPENRAL_BENCH__RANDOM_COMMANDS_HPP_
