/// @file
/// The `openral_hal` Python module. Each concept binds itself in its own bind_<concept>.cpp;
/// the order below matters only where one binding uses another's types as arguments.
/// To add a concept: declare `void bind_<concept>(py::module_ &)` in bindings.hpp, write
/// bind_<concept>.cpp (picked up by the CMake glob) and call it here.

#include "bindings.hpp"

PYBIND11_MODULE(openral_hal, m)
{
  namespace b = openral::bindings;
  m.doc() =
      "panda_mobile HAL from Python: typed commands, robot description, packer, decoder, "
      "accumulator and both backends (the same C++ code the node runs).";
  b::bind_commands(m);
  b::bind_description(m);
  b::bind_packer(m);
  b::bind_decoder(m);
  b::bind_accumulator(m);
  b::bind_backends(m);
  b::bind_episode(m);
  b::bind_policy_link(m);
}
