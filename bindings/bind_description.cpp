/// @file
/// The robot description (config/<robot>/robot.yaml) and its action layouts, read-only from
/// Python. Loading errors raise openral_hal.ConfigError with the C++ message (which names the
/// file and the field).

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>

#include "bindings.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_hal/robot_description.hpp"

namespace openral::bindings
{

void bind_description(py::module_ & m)
{
  using hal::ActionLayout;
  using hal::LayoutSlice;
  using hal::RobotDescription;

  py::register_exception<hal::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<hal::JointSpec>(m, "JointSpec", "One joint in wire order, with its limits.")
      .def_readonly("name", &hal::JointSpec::name)
      .def_readonly("lower", &hal::JointSpec::lower, "[rad] or [m]")
      .def_readonly("upper", &hal::JointSpec::upper, "[rad] or [m]")
      .def_readonly("velocity", &hal::JointSpec::velocity, "[rad/s] or [m/s]")
      .def_readonly("effort", &hal::JointSpec::effort, "[N m] or [N]; 0 = not torque-limited")
      .def("__repr__", [](const hal::JointSpec & j) {
        return "JointSpec('" + j.name + "', lower=" + std::to_string(j.lower) +
               ", upper=" + std::to_string(j.upper) + ")";
      });

  py::enum_<hal::SliceSource>(m, "SliceSource", "Where a layout slice takes its values from.")
      .value("BODY_TWIST", hal::SliceSource::kBodyTwist)
      .value("CARTESIAN_DELTA", hal::SliceSource::kCartesianDelta)
      .value("GRIPPER", hal::SliceSource::kGripper)
      .value("CONSTANT", hal::SliceSource::kConstant);

  py::class_<LayoutSlice>(
      m, "LayoutSlice",
      "Slots start+i get scale[i] * component(fields[i]) + offset[i], or defaults[i] when the "
      "surface is not commanded.")
      .def_readonly("name", &LayoutSlice::name)
      .def_readonly("source", &LayoutSlice::source)
      .def_readonly("start", &LayoutSlice::start)
      .def_readonly("fields", &LayoutSlice::fields, "component indices into the source's row")
      .def_readonly("scale", &LayoutSlice::scale)
      .def_readonly("offset", &LayoutSlice::offset)
      .def_readonly("defaults", &LayoutSlice::defaults)
      .def_property_readonly("width", &LayoutSlice::width)
      .def("__repr__", [](const LayoutSlice & s) {
        return "LayoutSlice('" + s.name + "', start=" + std::to_string(s.start) +
               ", width=" + std::to_string(s.width()) + ")";
      });

  py::class_<ActionLayout>(m, "ActionLayout", "An env action vector described as named slices.")
      .def_readonly("name", &ActionLayout::name)
      .def_readonly("size", &ActionLayout::size)
      .def_readonly("slices", &ActionLayout::slices)
      .def_readonly("defaults", &ActionLayout::defaults, "one per slot")
      .def("find", &ActionLayout::find, py::arg("slice_name"),
           py::return_value_policy::reference_internal,
           "@return the slice called slice_name, or None")
      .def("__len__", [](const ActionLayout & l) { return l.size; })
      .def("__repr__", [](const ActionLayout & l) {
        return "ActionLayout('" + l.name + "', size=" + std::to_string(l.size) + ")";
      });

  py::class_<hal::ControllerGains>(m, "ControllerGains", "OSC and servo gains.")
      .def_readonly("kp", &hal::ControllerGains::kp)
      .def_readonly("damping_ratio", &hal::ControllerGains::damping_ratio)
      .def_readonly("kp_null", &hal::ControllerGains::kp_null)
      .def_readonly("output_max", &hal::ControllerGains::output_max)
      .def_readonly("joint_kp", &hal::ControllerGains::joint_kp)
      .def_readonly("joint_damping_ratio", &hal::ControllerGains::joint_damping_ratio)
      .def_readonly("base_kp", &hal::ControllerGains::base_kp);

  py::class_<RobotDescription>(m, "RobotDescription", "A loaded robot description file.")
      .def_static(
          "load", &RobotDescription::load, py::arg("path"),
          "Load and validate a description file. Raises ConfigError naming the file and field.")
      .def_static("parse", &RobotDescription::parse, py::arg("yaml_text"),
                  py::arg("base_dir") = ".", py::arg("source_name") = "<string>",
                  "Parse YAML text (relative paths resolve against base_dir). Raises ConfigError.")
      .def_readonly("name", &RobotDescription::name)
      .def_readonly("model_path", &RobotDescription::model_path)
      .def_readonly("joints", &RobotDescription::joints)
      .def_property_readonly("joint_names",
                             [](const RobotDescription & d) {
                               std::vector<std::string> names;
                               for (const auto & j : d.joints) {
                                 names.push_back(j.name);
                               }
                               return names;
                             })
      .def_readonly("frames", &RobotDescription::frames)
      .def_readonly("end_effectors", &RobotDescription::end_effectors)
      .def_readonly("body_twist_frames", &RobotDescription::body_twist_frames)
      .def_readonly("cartesian_delta_frames", &RobotDescription::cartesian_delta_frames)
      .def_readonly("max_linear_speed", &RobotDescription::max_linear_speed)
      .def_readonly("max_angular_speed", &RobotDescription::max_angular_speed)
      .def_readonly("max_cartesian_delta", &RobotDescription::max_cartesian_delta)
      .def_readonly("gains", &RobotDescription::gains)
      .def_readonly("layouts", &RobotDescription::layouts)
      .def_readonly("default_layout", &RobotDescription::default_layout)
      .def("layout", &RobotDescription::layout, py::arg("layout_name") = "",
           py::return_value_policy::reference_internal,
           "The named layout ('' = default). Raises ConfigError if unknown.")
      .def("joint_index", &RobotDescription::joint_index, py::arg("joint_name"))
      .def("__repr__", [](const RobotDescription & d) {
        return "RobotDescription('" + d.name + "', joints=" + std::to_string(d.joints.size()) +
               ", layouts=" + std::to_string(d.layouts.size()) + ")";
      });
}

}  // namespace openral::bindings
