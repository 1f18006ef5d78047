#ifndef OPENRAL_BINDINGS__BINDINGS_HPP_
#define OPENRAL_BINDINGS__BINDINGS_HPP_

/// @file
/// Shared pieces of the `openral_hal` module: one bind_<concept>() per source file (called in
/// order from module.cpp) and the numpy / name conversion helpers they share.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <cstring>
#include <string>

#include "openral_hal/commands.hpp"

namespace openral::bindings
{
namespace py = pybind11;

/// Mode, DropReason, rows (JointPositions7/10/11, CartesianDelta, GripperPosition, BodyTwist),
/// ChunkHeader and the typed chunks.
void bind_commands(py::module_ & m);
/// ConfigError, JointSpec, LayoutSlice, ActionLayout, ControllerGains, RobotDescription.
void bind_description(py::module_ & m);
/// JointTarget, TickCommand, EnvAction, UnpackedAction, Packer.
void bind_packer(py::module_ & m);
/// Refused, Refusal, Decoder.
void bind_decoder(py::module_ & m);
/// AccumulatorConfig, AccumulatorCounters, Accumulator.
void bind_accumulator(py::module_ & m);
/// StepResult, Snapshot, Backend, MujocoBackend, DigitalTwin, PickPhase, ScriptedPick.
void bind_backends(py::module_ & m);
/// EpisodeRules (the seeded draw of an episode's initial state).
void bind_episode(py::module_ & m);
/// SlotInverse, LinkStatus, TickState, PolicyLink (a policy's DDS link to one node).
void bind_policy_link(py::module_ & m);

/// A C-contiguous float64 array, converted from any sequence of numbers.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// @return a writable numpy view of `n` doubles at `data`, keeping `owner` alive.
inline py::array_t<double> view(double * data, std::size_t n, py::handle owner)
{
  return py::array_t<double>({static_cast<py::ssize_t>(n)},
                             {static_cast<py::ssize_t>(sizeof(double))}, data, owner);
}

/// @return "(a, b)" for error messages.
inline std::string shape_str(const py::array & a)
{
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// Copy a 1-D sequence of exactly N numbers into `dst`. @throws ValueError naming `what`.
template <std::size_t N>
void assign(std::array<double, N> & dst, const DoubleArray & src, const char * what)
{
  if (src.ndim() != 1 || static_cast<std::size_t>(src.size()) != N) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(N) +
                          " values, got shape " + shape_str(src));
  }
  std::memcpy(dst.data(), src.data(), N * sizeof(double));
}

inline std::string to_string(const hal::Name & n)
{
  return std::string(n.text.data(), strnlen(n.text.data(), n.text.size()));
}

/// @throws ValueError if `s` does not fit a typed chunk's bounded name.
inline hal::Name to_name(const std::string & s, const char * what)
{
  if (s.size() > hal::kMaxNameLength || s.find('\0') != std::string::npos) {
    throw py::value_error(std::string(what) + ": at most " + std::to_string(hal::kMaxNameLength) +
                          " characters without NUL, got " + std::to_string(s.size()));
  }
  hal::Name n;
  std::memcpy(n.text.data(), s.data(), s.size());
  n.text[s.size()] = '\0';
  return n;
}

}  // namespace openral::bindings

#endif  // OPENRAL_BINDINGS__BINDINGS_HPP_
