/// @file
/// Both backends (MuJoCo, digital twin), their Snapshot, and the scripted pick from Python:
/// construct from the robot description, step with a packed env action, read the snapshot.

#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "openral_sim/backend.hpp"
#include "openral_sim/digital_twin.hpp"
#include "openral_sim/mujoco_backend.hpp"
#include "openral_sim/scripted_pick.hpp"

namespace openral::bindings
{
namespace
{

using sim::Backend;
using sim::Snapshot;
using sim::StepResult;

template <std::size_t N>
void array_property(py::class_<Snapshot> & cls, const char * name,
                    std::array<double, N> Snapshot::*field, const char * doc)
{
  cls.def_property(
      name,
      [field](py::object self) { return view((self.cast<Snapshot &>().*field).data(), N, self); },
      [field, name](Snapshot & s, const DoubleArray & v) { assign<N>(s.*field, v, name); }, doc);
}

/// Step with an EnvAction; a refused action raises ValueError after the backend has held the
/// world (time still advanced: the step contract), so Python sees an error, never NaN state.
StepResult step_checked(Backend & b, const hal::EnvAction & action)
{
  const StepResult r = b.step(action);
  if (r == StepResult::kRejectedAction) {
    throw py::value_error(std::string(b.name()) + " backend refused the env action (" +
                          std::to_string(action.size) +
                          " values; wrong length for the layout or not finite): world held, time "
                          "advanced one period");
  }
  return r;
}

StepResult step_values(Backend & b, const DoubleArray & values, const hal::JointTarget * joints)
{
  if (values.ndim() != 1 || static_cast<std::size_t>(values.size()) > hal::kMaxEnvSlots) {
    throw py::value_error("env action: expected a 1-D array of at most " +
                          std::to_string(hal::kMaxEnvSlots) + " values, got shape " +
                          shape_str(values));
  }
  hal::EnvAction a;
  a.size = static_cast<std::size_t>(values.size());
  std::memcpy(a.values.data(), values.data(), a.size * sizeof(double));
  if (joints != nullptr) {
    a.joints = *joints;
  }
  return step_checked(b, a);
}

/// obs[key]'s first N values. @throws ValueError naming the key if it is missing or shorter.
template <std::size_t N>
std::array<double, N> leading(const py::dict & obs, const char * key)
{
  if (!obs.contains(key)) throw py::value_error(std::string("observation: no '") + key + "'");
  const auto v = obs[key].cast<DoubleArray>();
  if (v.ndim() != 1 || static_cast<std::size_t>(v.size()) < N) {
    throw py::value_error(std::string("observation '") + key + "': expected at least " +
                          std::to_string(N) + " values, got shape " + shape_str(v));
  }
  std::array<double, N> out{};
  std::copy(v.data(), v.data() + N, out.begin());
  return out;
}

/// The scripted pick's input rebuilt from an OpenRalEnv observation (robosuite's keys): the same
/// arithmetic as openral_client.policies' Python reference, so the same actions follow.
Snapshot from_observation(const py::dict & obs)
{
  const auto base = leading<3>(obs, "robot0_base_pos");
  const auto base_q = leading<4>(obs, "robot0_base_quat");
  const auto fingers = leading<2>(obs, "robot0_gripper_qpos");
  const auto arm = leading<7>(obs, "robot0_joint_pos");
  Snapshot s;
  const double yaw = 2.0 * std::atan2(base_q[2], base_q[3]);
  const double opening = fingers[0] - fingers[1];
  s.base_pose = {base[0], base[1], yaw};
  s.position[0] = base[0];
  s.position[1] = base[1];
  s.position[2] = yaw;
  std::copy(arm.begin(), arm.end(), s.position.begin() + 3);
  s.position[10] = opening;
  s.gripper_opening = opening;
  s.ee_position = leading<3>(obs, "robot0_eef_pos");
  s.ee_orientation = leading<4>(obs, "robot0_eef_quat");
  if (obs.contains("obj_pos")) {
    s.has_object = true;
    s.object_position = leading<3>(obs, "obj_pos");
    s.object_orientation = leading<4>(obs, "obj_quat");
  }
  return s;
}

Snapshot snapshot_of(const Backend & b)
{
  Snapshot s;
  b.snapshot(s);
  return s;
}

}  // namespace

void bind_backends(py::module_ & m)
{
  py::enum_<StepResult> results(m, "StepResult");
  for (std::size_t i = 0; i < sim::kStepResultNames.size(); ++i) {
    results.value(sim::kStepResultNames[i], static_cast<StepResult>(i));
  }

  py::class_<Snapshot> snap(m, "Snapshot",
                            "World state after a step (docs/design.md §4 joint order).");
  snap.def(py::init<>())
      .def_readwrite("sim_time_ns", &Snapshot::sim_time_ns)
      .def_readwrite("ticks", &Snapshot::ticks)
      .def_readwrite("physics_steps", &Snapshot::physics_steps)
      .def_readwrite("gripper_opening", &Snapshot::gripper_opening)
      .def_readwrite("has_object", &Snapshot::has_object)
      .def_static("from_observation", &from_observation, py::arg("observation"),
                  "The scripted pick's input from an OpenRalEnv observation dict (robosuite's "
                  "keys): base pose, arm joints, gripper opening, EE and object poses.");
  array_property(snap, "position", &Snapshot::position, "[m]/[rad], 11 joints");
  array_property(snap, "velocity", &Snapshot::velocity, "[m/s]/[rad/s]");
  array_property(snap, "effort", &Snapshot::effort, "[N]/[N·m]");
  array_property(snap, "ee_position", &Snapshot::ee_position, "world [m]");
  array_property(snap, "ee_orientation", &Snapshot::ee_orientation, "quaternion x, y, z, w");
  array_property(snap, "base_pose", &Snapshot::base_pose, "x [m], y [m], yaw [rad]");
  array_property(snap, "object_position", &Snapshot::object_position, "world [m]");
  array_property(snap, "object_orientation", &Snapshot::object_orientation,
                 "quaternion x, y, z, w");
  array_property(snap, "last_cartesian_delta", &Snapshot::last_cartesian_delta, "normalized");

  py::class_<Backend>(m, "Backend", "One step per tick: step(action) advances exactly one period.")
      .def(
          "step", [](Backend & b, const DoubleArray & v) { return step_values(b, v, nullptr); },
          py::arg("action"),
          "Step with a packed env action (numpy). Raises ValueError if the backend refuses it.")
      .def(
          "step",
          [](Backend & b, const DoubleArray & v, const hal::JointTarget & j) {
            return step_values(b, v, &j);
          },
          py::arg("action"), py::arg("joints"))
      .def("step", &step_checked, py::arg("action"), "Step with an EnvAction from Packer.pack().")
      .def("snapshot", &snapshot_of)
      .def(
          "reset",
          [](Backend & b, const std::array<double, 3> & base_pose,
             const std::array<double, 7> & arm, const std::array<double, 7> & object_pose) {
            sim::InitialState s;
            s.base_pose = base_pose;
            s.arm = arm;
            s.object_pose = object_pose;
            return b.reset(s);
          },
          py::arg("base_pose"), py::arg("arm"),
          py::arg("object_pose") = std::array<double, 7>{0, 0, 0, 0, 0, 0, 1},
          "Start an episode from this state (object: x, y, z, qx, qy, qz, qw); sim time carries "
          "on. @return False if the backend has no reset.")
      .def_property_readonly("can_reset", &Backend::can_reset)
      .def_property_readonly("period_ns", &Backend::period_ns)
      .def_property_readonly("name", &Backend::name);

  py::class_<sim::MujocoBackend, Backend>(m, "MujocoBackend", "MuJoCo 2.2 physics backend.")
      .def(py::init([](const hal::RobotDescription & d, const std::string & layout,
                       std::int64_t period_ns) {
             return std::make_unique<sim::MujocoBackend>(d, layout, period_ns);
           }),
           py::arg("description"), py::arg("layout") = "", py::arg("period_ns") = 50000000);

  py::class_<sim::DigitalTwin, Backend>(m, "DigitalTwin", "Kinematic digital twin (ADR-0028c).")
      .def(py::init([](const hal::RobotDescription & d, const std::string & layout,
                       std::int64_t period_ns) {
             return std::make_unique<sim::DigitalTwin>(d, layout, period_ns);
           }),
           py::arg("description"), py::arg("layout") = "", py::arg("period_ns") = 50000000);

  py::enum_<sim::PickPhase> phases(m, "PickPhase");
  for (std::size_t i = 0; i < sim::kPickPhaseNames.size(); ++i) {
    phases.value(sim::kPickPhaseNames[i], static_cast<sim::PickPhase>(i));
  }

  py::class_<sim::PickScriptParams>(m, "PickScriptParams", "Phases and gains of the scripted pick.")
      .def(py::init<>())
      .def_readwrite("reach", &sim::PickScriptParams::reach)
      .def_readwrite("v_base", &sim::PickScriptParams::v_base)
      .def_readwrite("hover", &sim::PickScriptParams::hover)
      .def_readwrite("lift", &sim::PickScriptParams::lift)
      .def_readwrite("close_ticks", &sim::PickScriptParams::close_ticks)
      .def_readwrite("hold_ticks", &sim::PickScriptParams::hold_ticks)
      .def_readwrite("phase_timeout", &sim::PickScriptParams::phase_timeout);

  py::class_<sim::ScriptedPick>(m, "ScriptedPick",
                                "Closed-loop scripted pick driven by snapshots only.")
      .def(py::init<const sim::PickScriptParams &>(), py::arg("params") = sim::PickScriptParams{})
      .def("next", &sim::ScriptedPick::next, py::arg("snapshot"),
           "Advance one tick: the TickCommand to send.")
      .def_property_readonly("phase", &sim::ScriptedPick::phase)
      .def_property_readonly("grasp_point", &sim::ScriptedPick::grasp_point);
}

}  // namespace openral::bindings
