#ifndef OPENRAL_BENCH__FREE_SPACE_HPP_
#define OPENRAL_BENCH__FREE_SPACE_HPP_

// Does a joint-space motion keep the hand clear of the table, the floor and the kettle? Forward
// kinematics in a scratch copy of the MJCF, for RandomCommands. Why: a random joint target can
// drive the palm or a pad into the table; the contact then pushes a wrist joint past its velocity
// limit against a saturated 12 N·m motor and drags a finger along its slide by friction the
// finger's 70 N actuator cannot hold against. Those are impacts, not a command the envelope can
// shape, so the property test's commands stay in free space, as a policy's would.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "openral_hal/robot_description.hpp"
#include "openral_sim/backend.hpp"

namespace openral::bench
{

class FreeSpace
{
public:
  explicit FreeSpace(const hal::RobotDescription & d)
      : model_(load(d.model_path.string()), mj_deleteModel),
        data_(mj_makeData(model_.get()), mj_deleteData)
  {
    for (std::size_t i = 0; i < kBody; ++i) {
      const int j = mj_name2id(model_.get(), mjOBJ_JOINT, d.joints[i].name.c_str());
      if (j < 0) throw std::runtime_error("free space: no joint " + d.joints[i].name);
      qpos_[i] = model_->jnt_qposadr[j];
    }
    for (std::size_t g = 0; g < kHand.size(); ++g) {
      hand_[g] = mj_name2id(model_.get(), mjOBJ_GEOM, kHand[g]);
      if (hand_[g] < 0) throw std::runtime_error(std::string("free space: no geom ") + kHand[g]);
    }
    table_top_ = model_->geom_pos[3 * mj_name2id(model_.get(), mjOBJ_GEOM, "table_top") + 2] +
                 model_->geom_size[3 * mj_name2id(model_.get(), mjOBJ_GEOM, "table_top") + 2];
  }

  /// True if every hand geom stays clear along the rate-limited path from the measured state
  /// `s` to `target` (wire joints 0..9; each joint at `speed` [units/s] until it arrives, as
  /// the backend's limiter moves its reference), sampled every 20 ms from 100 ms on.
  bool path_clear(const sim::Snapshot & s, const std::array<double, hal::kJointCount> & target,
                  const std::array<double, hal::kJointCount> & speed)
  {
    double duration = 0.0;
    for (std::size_t i = 0; i < kBody; ++i)
      duration = std::max(duration, std::abs(target[i] - s.position[i]) / speed[i]);
    for (double t = 0.0;; t += 0.02) {
      for (std::size_t i = 0; i < kBody; ++i) {
        const double step = speed[i] * std::min(t, duration);
        data_->qpos[qpos_[i]] = s.position[i] + std::clamp(target[i] - s.position[i], -step, step);
      }
      // The first 100 ms are the arm's momentum more than the target's: skipped, so that an
      // arm a little too close can still be sent away.
      if (t >= 0.1 && !clear(s.object_position)) return false;
      if (t >= duration) return true;
    }
  }

  /// True if the hand at the measured state `s` is clear (for the OSC, which cannot be
  /// predicted: it turns back instead).
  bool now_clear(const sim::Snapshot & s)
  {
    for (std::size_t i = 0; i < kBody; ++i) data_->qpos[qpos_[i]] = s.position[i];
    return clear(s.object_position);
  }

private:
  static constexpr std::size_t kBody = 10;
  static constexpr std::array<const char *, 3> kHand{"hand_palm", "left_pad", "right_pad"};
  static constexpr double kClearance = 0.06;     ///< [m] above the table top, whatever x, y
  static constexpr double kObjectRadius = 0.3;   ///< [m] horizontal keep-out around the kettle
  static constexpr double kObjectHeight = 0.30;  ///< [m] above its origin (handle top +0.13)

  static mjModel * load(const std::string & path)
  {
    char error[512] = "";
    mjModel * m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    if (m == nullptr) throw std::runtime_error("free space: " + path + ": " + error);
    return m;
  }

  bool clear(const std::array<double, 3> & object)
  {
    mj_kinematics(model_.get(), data_.get());
    for (const int g : hand_) {
      const double * p = data_->geom_xpos + 3 * g;
      const double low = p[2] - model_->geom_rbound[g];
      if (low < table_top_ + kClearance) return false;
      if (std::hypot(p[0] - object[0], p[1] - object[1]) < kObjectRadius &&
          low < object[2] + kObjectHeight)
        return false;
    }
    return true;
  }

  std::unique_ptr<mjModel, decltype(&mj_deleteModel)> model_;
  std::unique_ptr<mjData, decltype(&mj_deleteData)> data_;
  std::array<int, kBody> qpos_{};
  std::array<int, 3> hand_{};
  double table_top_{0.0};
};

}  // namespace openral::bench

#endif  // OPENRAL_BENCH__FREE_SPACE_HPP_
