/// @file
/// One tick's command (TickCommand, JointTarget), the env action (EnvAction) and the
/// layout-driven Packer, with numpy in and out.

#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "openral_hal/packer.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_hal/tick_command.hpp"

namespace openral::bindings
{
namespace
{

/// A 6-vector argument given either as the typed row or as any sequence of 6 numbers.
template <typename Row>
Row six_from(const py::handle & obj, std::array<double, 6> Row::*field, const char * what)
{
  if (py::isinstance<Row>(obj)) {
    return obj.cast<Row>();
  }
  Row r;
  assign<6>(r.*field, obj.cast<DoubleArray>(), what);
  return r;
}

py::array_t<double> values_copy(const hal::EnvAction & a)
{
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(a.size)};
  py::array_t<double> out(shape);
  std::memcpy(out.mutable_data(), a.values.data(), a.size * sizeof(double));
  return out;
}

}  // namespace

void bind_packer(py::module_ & m)
{
  using hal::EnvAction;
  using hal::JointTarget;
  using hal::Packer;
  using hal::TickCommand;

  m.attr("JOINT_COUNT") = hal::kJointCount;
  m.attr("MAX_ENV_SLOTS") = hal::kMaxEnvSlots;

  py::class_<JointTarget>(m, "JointTarget", "Joint-space targets in wire order (11).")
      .def(py::init<>())
      .def_readwrite("arm", &JointTarget::arm, "q[3..9] drive the arm in joint space")
      .def_readwrite("hold_arm", &JointTarget::hold_arm,
                     "watchdog hold: the arm holds its measured position")
      .def_readwrite("base", &JointTarget::base, "q[0..2] drive the base to a pose")
      .def_property(
          "q",
          [](py::object self) {
            return view(self.cast<JointTarget &>().q.data(), hal::kJointCount, self);
          },
          [](JointTarget & t, const DoubleArray & v) { assign<hal::kJointCount>(t.q, v, "q"); });

  py::class_<TickCommand>(m, "TickCommand", "One tick's merged command (the packer's input).")
      .def(py::init<>())
      .def_readwrite("trace_id", &TickCommand::trace_id)
      .def_readwrite("cartesian", &TickCommand::cartesian, "CartesianDelta; zero = hold pose")
      .def_readwrite("base_twist", &TickCommand::base_twist, "BodyTwist; zero = stop")
      .def_readwrite("gripper_commanded", &TickCommand::gripper_commanded)
      .def_readwrite("gripper_opening", &TickCommand::gripper_opening, "[m]")
      .def_readwrite("joints", &TickCommand::joints)
      .def_readwrite("watchdog_tripped", &TickCommand::watchdog_tripped);

  py::class_<EnvAction>(m, "EnvAction", "Env action slots (layout-defined) plus joint targets.")
      .def(py::init<>())
      .def(
          py::init([](const DoubleArray & values) {
            if (values.ndim() != 1 || static_cast<std::size_t>(values.size()) > hal::kMaxEnvSlots) {
              throw py::value_error("values: expected a 1-D array of at most " +
                                    std::to_string(hal::kMaxEnvSlots) + " slots");
            }
            EnvAction a;
            a.size = static_cast<std::size_t>(values.size());
            std::memcpy(a.values.data(), values.data(), a.size * sizeof(double));
            return a;
          }),
          py::arg("values"))
      .def_readonly("size", &EnvAction::size)
      .def_property_readonly(
          "values",
          [](py::object self) {
            EnvAction & a = self.cast<EnvAction &>();
            return view(a.values.data(), a.size, self);
          },
          "numpy view of the size valid slots")
      .def_readwrite("joints", &EnvAction::joints);

  py::class_<hal::UnpackedAction>(m, "UnpackedAction", "An env action read back in command units.")
      .def_readonly("cartesian", &hal::UnpackedAction::cartesian)
      .def_readonly("base_twist", &hal::UnpackedAction::base_twist)
      .def_readonly("has_gripper", &hal::UnpackedAction::has_gripper)
      .def_readonly("gripper_opening", &hal::UnpackedAction::gripper_opening);

  py::class_<Packer>(m, "Packer", "TickCommand -> env action, driven by an ActionLayout.")
      .def(py::init<const hal::ActionLayout &>(), py::arg("layout"))
      .def(py::init([](const hal::RobotDescription & d, const std::string & layout_name) {
             return Packer(d.layout(layout_name));
           }),
           py::arg("description"), py::arg("layout_name") = "",
           "Packer for a layout of the description ('' = its default). Raises ConfigError.")
      .def_property_readonly("size", &Packer::size)
      .def(
          "pack",
          [](const Packer & p, const TickCommand & cmd) {
            EnvAction a;
            p.pack(cmd, a);
            return values_copy(a);
          },
          py::arg("command"), "@return the env action slots as a float64 array of length size")
      .def(
          "pack",
          [](const Packer & p, const py::object & cartesian, const py::object & body_twist,
             std::optional<double> gripper) {
            TickCommand cmd;
            if (!cartesian.is_none()) {
              cmd.cartesian = six_from(cartesian, &hal::CartesianDelta::delta, "cartesian");
            }
            if (!body_twist.is_none()) {
              cmd.base_twist = six_from(body_twist, &hal::BodyTwist::twist, "body_twist");
            }
            if (gripper) {
              cmd.gripper_commanded = true;
              cmd.gripper_opening = *gripper;
            }
            EnvAction a;
            p.pack(cmd, a);
            return values_copy(a);
          },
          py::kw_only(), py::arg("cartesian") = py::none(), py::arg("body_twist") = py::none(),
          py::arg("gripper") = py::none(),
          "Convenience: pack one tick from a 6-vector OSC delta, a 6-vector body twist and a "
          "gripper opening [m]; None = not commanded (zero / layout default).")
      .def(
          "pack_env",
          [](const Packer & p, const TickCommand & cmd) {
            EnvAction a;
            p.pack(cmd, a);
            return a;
          },
          py::arg("command"), "@return the full EnvAction (slots and joint targets)")
      .def(
          "unpack",
          [](const Packer & p, const EnvAction & a) -> std::optional<hal::UnpackedAction> {
            hal::UnpackedAction u;
            if (!p.unpack(a, u)) {
              return std::nullopt;
            }
            return u;
          },
          py::arg("action"),
          "@return the action in command units, or None if size or values are bad");
}

}  // namespace openral::bindings
