#include "openral_sim/mujoco_backend.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "arm_dynamics.hpp"
#include "base_servo.hpp"
#include "joint_envelope.hpp"
#include "joint_pd_controller.hpp"
#include "model_map.hpp"
#include "mujoco_handles.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_hal/packer.hpp"
#include "openral_sim/joint_limiter.hpp"
#include "openral_sim/ros_mujoco_state.hpp"
#include "osc_controller.hpp"
#include "substep_plan.hpp"

namespace openral::sim
{

using detail::kArmJoints;
using detail::kBaseJoints;
using detail::kBodyJoints;

namespace
{

constexpr std::array<int, 3> kWarningsThatReset{mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
/// Written into every mjData warning counter before a tick. mj_warning only prints (and
/// appends to MUJOCO_LOG.TXT) when a counter is 0, so this keeps MuJoCo silent on the tick
/// path; and since mj_resetData zeroes the counters, "still the sentinel" is a reliable
/// "nothing happened" signal.
constexpr int kWarningSentinel = 1 << 20;
constexpr double kFingerStopMargin = 0.0005;  ///< [m], see control()

}  // namespace

struct MujocoBackend::Impl
{
  std::filesystem::path path;
  detail::ModelPtr model;
  detail::DataPtr data;
  hal::Packer packer;
  detail::ModelMap map;
  std::int64_t period_ns;
  detail::SubstepPlan substep_plan;
  int substeps;
  detail::BaseLimits base_limits;
  double base_kp;
  detail::JointPdGains joint_gains;
  JointLimiter limiter;
  double substep_s;
  std::array<double, kArmJoints> posture{};
  detail::ArmDynamics dyn;
  detail::OscController osc;

  // Commands in force (kept when an action is rejected).
  bool arm_joint_mode{false};
  std::array<double, kArmJoints> arm_target{};
  /// The rate-limited target the joint PD servos to: steps toward arm_target by at most
  /// velocity * timestep per substep. Restarted from the measured position on entering joint
  /// mode or a watchdog hold.
  std::array<double, kArmJoints> arm_reference{};
  bool reference_live{false};
  bool holding{false};                ///< in a watchdog hold, arm_target latched at its start
  double gripper_reference{0.08};     ///< rate-limited opening target [m]
  std::array<double, 3> base_ctrl{};  ///< ramped world velocity commands [m/s, m/s, rad/s]
  bool base_pose_mode{false};
  std::array<double, 3> base_target{};
  std::array<double, 3> base_twist{};
  double gripper_opening{0.08};
  std::array<double, 6> last_delta{};

  // Last good state (tick start), for rollback on divergence.
  std::vector<double> saved_qpos;
  std::vector<double> saved_qvel;
  std::vector<double> saved_act;
  std::vector<double> saved_warmstart;
  std::uint64_t divergences{0};
  std::uint64_t overflows{0};  ///< steps that hit the contact / constraint budget

  std::int64_t time_ns{0};
  std::uint64_t ticks{0};

  Impl(const hal::RobotDescription & description, const std::string & layout_name,
       std::int64_t period, const MujocoOptions & options, detail::ModelPtr loaded)
      : path(description.model_path),
        model(std::move(loaded)),
        data(detail::make_data(model.get(), path)),
        packer(description.layout(layout_name)),
        map(detail::resolve_model(model.get(), description, options, path)),
        period_ns(period),
        substep_plan(detail::plan_substeps(period, model->opt.timestep)),
        substeps(substep_plan.count),
        base_limits{description.max_linear_speed, description.max_angular_speed},
        base_kp(description.gains.base_kp),
        joint_gains{description.gains.joint_kp, 2.0 * description.gains.joint_damping_ratio *
                                                    std::sqrt(description.gains.joint_kp)},
        limiter(description),
        substep_s(substep_plan.substep_s),
        posture(home_posture(model.get(), map)),
        osc(model.get(), map, description.gains, posture),
        saved_qpos(static_cast<std::size_t>(model->nq)),
        saved_qvel(static_cast<std::size_t>(model->nv)),
        saved_act(static_cast<std::size_t>(model->na)),
        saved_warmstart(static_cast<std::size_t>(model->nv))
  {
    // This backend owns its model copy: its substeps sum to the tick (the renderer loads its own).
    model->opt.timestep = substep_plan.substep_s;
    reset();
  }

  /// Arm posture of the home keyframe (or qpos0). Setup.
  static std::array<double, kArmJoints> home_posture(const mjModel * m,
                                                     const detail::ModelMap & map)
  {
    const double * q = map.home_key >= 0
                           ? m->key_qpos + static_cast<std::ptrdiff_t>(map.home_key) * m->nq
                           : m->qpos0;
    std::array<double, kArmJoints> p{};
    for (int k = 0; k < kArmJoints; ++k) {
      p[static_cast<std::size_t>(k)] = q[map.qpos[static_cast<std::size_t>(kBaseJoints + k)]];
    }
    return p;
  }

  /// Tick-safe: resets data in place, runs one mj_forward (arena scratch only).
  void reset() noexcept
  {
    restart(nullptr);
    time_ns = 0;
    ticks = 0;
    divergences = 0;
    overflows = 0;
  }

  /// The home keyframe (or qpos0), then `state` if given, and every command and controller
  /// state as at load. Leaves the clock and the counters alone. Tick-safe.
  void restart(const InitialState * state) noexcept
  {
    mjModel * m = model.get();
    mjData * d = data.get();
    if (map.home_key >= 0) {
      mj_resetDataKeyframe(m, d, map.home_key);
    } else {
      mj_resetData(m, d);
    }
    if (state != nullptr) {
      write_base_and_arm(map, state->base_pose, state->arm, d->qpos);
      write_object_pose(map, state->object_pose, d->qpos);
    }
    mj_forward(m, d);
    arm_joint_mode = false;
    reference_live = false;
    holding = false;
    base_pose_mode = false;
    base_twist = {};
    base_ctrl = {};
    last_delta = {};
    gripper_opening = read_gripper(map, d->qpos);
    gripper_reference = gripper_opening;
    for (int k = 0; k < kArmJoints; ++k) {
      arm_target[static_cast<std::size_t>(k)] =
          d->qpos[map.qpos[static_cast<std::size_t>(kBaseJoints + k)]];
    }
    arm_reference = {};
    base_target = {};
    osc.set_goal(m, d, map, last_delta);
  }

  /// Take the accepted action's commands. Tick-safe.
  void apply(const hal::UnpackedAction & u, const hal::JointTarget & joints) noexcept
  {
    last_delta = u.cartesian.delta;
    if (joints.hold_arm) {
      if (!holding) {  // latch where the arm IS, not where a trajectory had sent it
        for (std::size_t k = 0; k < kArmJoints; ++k) {
          const std::size_t w = kBaseJoints + k;
          arm_target[k] = limiter.clamp(w, data->qpos[map.qpos[w]]);
        }
        holding = true;
        reference_live = false;
      }
      arm_joint_mode = true;
    } else {
      holding = false;
      arm_joint_mode = joints.arm;
      if (arm_joint_mode) {
        for (std::size_t k = 0; k < kArmJoints; ++k) {
          const std::size_t w = kBaseJoints + k;
          arm_target[k] = limiter.clamp(w, joints.q[w]);
        }
      } else {
        osc.set_goal(model.get(), data.get(), map, u.cartesian.delta);
        reference_live = false;
      }
    }
    base_pose_mode = joints.base;
    for (std::size_t i = 0; i < 3; ++i) {
      base_target[i] = limiter.clamp(i, joints.q[i]);
    }
    base_twist = {u.base_twist.twist[0], u.base_twist.twist[1], u.base_twist.twist[5]};
    if (u.has_gripper) {
      gripper_opening = limiter.clamp(hal::kJointCount - 1, u.gripper_opening);
    }
  }

  /// Write ctrl for the current substep (after mj_step1). Tick-safe.
  void control() noexcept
  {
    const mjModel * m = model.get();
    mjData * d = data.get();
    // The base first: its servo forces this substep are known, and the arm controllers below
    // work in the model of an arm on that driven base (ArmDynamics::update).
    const std::array<double, 3> pose{d->qpos[map.qpos[0]], d->qpos[map.qpos[1]],
                                     d->qpos[map.qpos[2]]};
    std::array<double, 3> v = base_pose_mode
                                  ? detail::base_pose_servo(pose, base_target, base_kp, base_limits)
                                  : detail::base_twist_to_world(pose[2], base_twist, base_limits);
    // A base-frame twist inside the command limits can still exceed a slide's own velocity
    // limit once rotated (vx = vy = 1 at 45°): scale the linear part down together.
    const double over = std::max(
        {1.0, std::abs(v[0]) / limiter.velocity_cap(0), std::abs(v[1]) / limiter.velocity_cap(1)});
    v = {v[0] / over, v[1] / over,
         std::clamp(v[2], -limiter.velocity_cap(2), limiter.velocity_cap(2))};
    Eigen::Vector3d f_base;
    for (std::size_t i = 0; i < 3; ++i) {
      base_ctrl[i] = limiter.ramp_base(base_ctrl[i], v[i], substep_s);
      d->ctrl[map.actuator[i]] = base_ctrl[i];
      f_base[static_cast<int>(i)] = detail::actuator_force(m, d, map.actuator[i]);
    }
    dyn.update(m, d, map, f_base);
    std::array<double, kArmJoints> tau{};
    if (arm_joint_mode) {
      for (std::size_t k = 0; k < kArmJoints; ++k) {
        const std::size_t w = kBaseJoints + k;
        const double q = dyn.q[static_cast<int>(k)];
        arm_reference[k] =
            limiter.step_toward(w, reference_live ? arm_reference[k] : q, arm_target[k], substep_s);
      }
      reference_live = true;
      detail::joint_pd_torques(dyn, arm_reference, joint_gains, map, tau);
    } else {
      osc.compute(m, d, map, dyn, tau);
    }
    (void)detail::saturate_in_joint_space(dyn, limiter, substep_s, map, tau, arm_joint_mode);
    for (std::size_t k = 0; k < kArmJoints; ++k) {
      d->ctrl[map.actuator[kBaseJoints + k]] = tau[k];
    }
    const std::size_t g = hal::kJointCount - 1;
    gripper_reference = limiter.step_toward(g, gripper_reference, gripper_opening, substep_s);
    for (std::size_t f = 0; f < 2; ++f) {
      // A position servo aimed exactly at a finger's joint stop settles into the soft stop: aim
      // kFingerStopMargin short of it (an object still stops the fingers first).
      d->ctrl[map.finger_actuator[f]] =
          std::clamp(0.5 * gripper_reference, map.finger_ctrl_lo[f] + kFingerStopMargin,
                     map.finger_ctrl_hi[f] - kFingerStopMargin);
    }
  }

  /// Tick-safe.
  void save_state() noexcept
  {
    const mjData * d = data.get();
    std::copy_n(d->qpos, saved_qpos.size(), saved_qpos.begin());
    std::copy_n(d->qvel, saved_qvel.size(), saved_qvel.begin());
    std::copy_n(d->act, saved_act.size(), saved_act.begin());
    std::copy_n(d->qacc_warmstart, saved_warmstart.size(), saved_warmstart.begin());
  }

  /// Set every warning counter to the sentinel (see kWarningSentinel). Tick-safe.
  void set_warning_counters_to_sentinel() noexcept
  {
    mjData * d = data.get();
    for (int w = 0; w < mjNWARNING; ++w) {
      d->warning[w].number = kWarningSentinel;
    }
  }

  /// @return true if the state is finite and MuJoCo did not reset itself this tick; counts
  /// contact / constraint overflows. Tick-safe.
  bool healthy() noexcept
  {
    const mjModel * m = model.get();
    const mjData * d = data.get();
    bool ok = true;
    for (const int w : kWarningsThatReset) {
      ok = ok && d->warning[w].number == kWarningSentinel;
    }
    for (const int w : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL}) {
      const int n = d->warning[w].number;
      overflows += n > kWarningSentinel ? static_cast<std::uint64_t>(n - kWarningSentinel) : 0u;
    }
    for (int i = 0; i < m->nq && ok; ++i) {
      ok = std::isfinite(d->qpos[i]);
    }
    for (int i = 0; i < m->nv && ok; ++i) {
      ok = std::isfinite(d->qvel[i]) && std::isfinite(d->qacc[i]);
    }
    return ok;
  }

  /// Tick-safe.
  void restore_state() noexcept
  {
    mjData * d = data.get();
    std::copy(saved_qpos.begin(), saved_qpos.end(), d->qpos);
    std::copy(saved_qvel.begin(), saved_qvel.end(), d->qvel);
    std::copy(saved_act.begin(), saved_act.end(), d->act);
    std::copy(saved_warmstart.begin(), saved_warmstart.end(), d->qacc_warmstart);
    mj_forward(model.get(), d);
  }

  /// Tick-safe.
  StepResult step(const EnvAction & action) noexcept
  {
    StepResult result = StepResult::kOk;
    hal::UnpackedAction u;
    if (packer.unpack(action, u)) {
      apply(u, action.joints);
    } else {
      result = StepResult::kRejectedAction;  // previous commands (and OSC goal) stay in force
    }
    save_state();
    set_warning_counters_to_sentinel();
    // The data always holds mj_step1's results for the current state (done at reset and at the
    // end of every substep), so each substep is controller -> mj_step2 -> mj_step1: the same
    // work as mj_step, and the snapshot reads kinematics consistent with qpos.
    const mjModel * m = model.get();
    mjData * d = data.get();
    for (int s = 0; s < substeps; ++s) {
      control();
      mj_step2(m, d);
      mj_step1(m, d);
    }
    if (!healthy()) {
      restore_state();
      ++divergences;
      result = StepResult::kDiverged;
    }
    ++ticks;
    time_ns += period_ns;
    return result;
  }

  /// Tick-safe.
  void snapshot(Snapshot & out) const noexcept
  {
    const mjData * d = data.get();
    out = Snapshot{};
    out.sim_time_ns = time_ns;
    out.ticks = ticks;
    out.physics_steps = ticks;
    for (std::size_t i = 0; i < static_cast<std::size_t>(kBodyJoints); ++i) {
      out.position[i] = d->qpos[map.qpos[i]];
      out.velocity[i] = d->qvel[map.dof[i]];
      out.effort[i] = d->actuator_force[map.actuator[i]];
    }
    const std::size_t g = hal::kJointCount - 1;
    out.position[g] = read_gripper(map, d->qpos);
    out.velocity[g] = d->qvel[map.finger_dof[0]] + d->qvel[map.finger_dof[1]];
    // Force conjugate to the opening with symmetric fingers: the mean finger force.
    out.effort[g] = 0.5 * (d->actuator_force[map.finger_actuator[0]] +
                           d->actuator_force[map.finger_actuator[1]]);
    out.gripper_opening = out.position[g];
    out.base_pose = {out.position[0], out.position[1], out.position[2]};
    const int site = map.ee_site;
    for (int i = 0; i < 3; ++i) {
      out.ee_position[static_cast<std::size_t>(i)] = d->site_xpos[3 * site + i];
    }
    mjtNum quat[4];
    mju_mat2Quat(quat, d->site_xmat + 9 * site);
    out.ee_orientation = xyzw_from_wxyz(quat);
    out.has_object = read_object_pose(map, d->qpos, out.object_position, out.object_orientation);
    out.last_cartesian_delta = last_delta;
  }
};

MujocoBackend::MujocoBackend(const hal::RobotDescription & description,
                             const std::string & layout_name, std::int64_t period_ns,
                             const MujocoOptions & options)
    : impl_(std::make_unique<Impl>(description, layout_name, period_ns, options,
                                   detail::load_model(description.model_path)))
{}

MujocoBackend::~MujocoBackend() = default;

void check_description_against_model(const hal::RobotDescription & description,
                                     const MujocoOptions & options)
{
  const detail::ModelPtr model = detail::load_model(description.model_path);
  (void)detail::resolve_model(model.get(), description, options, description.model_path);
}

StepResult MujocoBackend::step(const EnvAction & action) noexcept { return impl_->step(action); }

void MujocoBackend::snapshot(Snapshot & out) const noexcept { impl_->snapshot(out); }

std::int64_t MujocoBackend::period_ns() const noexcept { return impl_->period_ns; }

int MujocoBackend::substeps() const noexcept { return impl_->substeps; }

double MujocoBackend::substep_s() const noexcept { return impl_->substep_s; }

double MujocoBackend::model_timestep_s() const noexcept
{
  return impl_->substep_plan.model_timestep_s;
}
double MujocoBackend::mujoco_time() const noexcept { return impl_->data->time; }

std::size_t MujocoBackend::visual_state_size() const noexcept
{
  return static_cast<std::size_t>(impl_->model->nq);
}

void MujocoBackend::copy_visual_state(double * out) const noexcept
{
  std::copy(impl_->data->qpos, impl_->data->qpos + impl_->model->nq, out);
}

std::filesystem::path MujocoBackend::model_path() const { return impl_->path; }

void MujocoBackend::reset() noexcept { impl_->reset(); }

bool MujocoBackend::reset(const InitialState & state) noexcept
{
  // mjData::time is MuJoCo's own clock (mujoco_time()): it must not run backwards either.
  const double time = impl_->data->time;
  impl_->restart(&state);
  impl_->data->time = time;
  return true;
}

std::uint64_t MujocoBackend::divergences() const noexcept { return impl_->divergences; }

std::uint64_t MujocoBackend::budget_overflows() const noexcept { return impl_->overflows; }

}  // namespace openral::sim
