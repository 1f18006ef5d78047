/// @file
/// The episode rules from Python: the seeded draw of an initial state from the robot
/// description's reset ranges (the node's own EpisodeRules), so a policy can know where an
/// episode starts without asking the node.

#include <pybind11/stl.h>

#include <array>
#include <tuple>

#include "bindings.hpp"
#include "openral_hal/episode.hpp"

namespace openral::bindings
{

void bind_episode(py::module_ & m)
{
  using hal::EpisodeRules;
  py::class_<EpisodeRules>(m, "EpisodeRules",
                           "Seeded initial states from the description's reset: ranges.")
      .def(py::init<const hal::RobotDescription &>(), py::arg("description"))
      .def_property_readonly("has_ranges", &EpisodeRules::has_ranges)
      .def(
          "draw",
          [](const EpisodeRules & r, std::uint64_t seed) {
            if (!r.has_ranges()) {
              throw py::value_error("the robot description declares no reset: ranges");
            }
            const hal::InitialState s = r.draw(seed);
            return std::make_tuple(s.base_pose, s.arm, s.object_pose);
          },
          py::arg("seed"),
          "(base_pose [x, y, yaw], arm [7], object_pose [x, y, z, qx, qy, qz, qw]) for `seed`, "
          "bit for bit what the node draws.");
}

}  // namespace openral::bindings
