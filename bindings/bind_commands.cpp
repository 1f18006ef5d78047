/// @file
/// Typed commands: the Mode and DropReason enums, one class per row type (numpy fields that
/// are live views into the C++ struct), the shared ChunkHeader and one class per typed chunk.

#include <pybind11/stl.h>

#include <string>
#include <type_traits>

#include "bindings.hpp"
#include "openral_hal/drop_reason.hpp"

namespace openral::bindings
{
namespace
{

using hal::Chunk;
using hal::CommandTraits;

// ---- row values as contiguous doubles (const or not) --------------------------------------------
template <typename Row>
auto * row_values(Row & r)
{
  using R = std::remove_const_t<Row>;
  if constexpr (std::is_same_v<R, hal::GripperPosition>) {
    return &r.opening;
  } else if constexpr (std::is_same_v<R, hal::CartesianDelta>) {
    return r.delta.data();
  } else if constexpr (std::is_same_v<R, hal::BodyTwist>) {
    return r.twist.data();
  } else {
    return r.q.data();
  }
}

template <typename Row>
bool rows_equal(const Row & a, const Row & b)
{
  const double * x = row_values(a);
  const double * y = row_values(b);
  for (std::size_t i = 0; i < CommandTraits<Row>::kWidth; ++i) {
    if (!(x[i] == y[i])) {
      return false;
    }
  }
  return true;
}

bool headers_equal(const hal::ChunkHeader & a, const hal::ChunkHeader & b)
{
  return a.trace_id == b.trace_id && a.chunk_count == b.chunk_count && a.stamp_ns == b.stamp_ns &&
         to_string(a.frame_id) == to_string(b.frame_id) &&
         to_string(a.ee_name) == to_string(b.ee_name);
}

template <typename Row>
std::string row_repr(const char * cls, const Row & r)
{
  constexpr std::size_t n = CommandTraits<Row>::kWidth;
  const double * v = row_values(r);
  std::string s = std::string(cls) + "([";
  for (std::size_t i = 0; i < n; ++i) {
    s += (i ? ", " : "") + py::repr(py::float_(v[i])).template cast<std::string>();
  }
  return s + "])";
}

/// A row type whose payload is one std::array field (every row but the gripper).
template <typename Row, std::size_t N>
void bind_array_row(py::module_ & m, const char * cls, std::array<double, N> Row::*field,
                    const char * field_name, const char * doc)
{
  static_assert(CommandTraits<Row>::kWidth == N);
  py::class_<Row>(m, cls, doc)
      .def(py::init<>(), "All zeros.")
      .def(py::init([field, field_name](const DoubleArray & values) {
             Row r;
             assign<N>(r.*field, values, field_name);
             return r;
           }),
           py::arg(field_name))
      .def_property(
          field_name,
          [field](py::object self) { return view((self.cast<Row &>().*field).data(), N, self); },
          [field, field_name](Row & r, const DoubleArray & values) {
            assign<N>(r.*field, values, field_name);
          },
          "numpy view (writes go to the command)")
      .def_property_readonly_static("mode", [](py::object) { return CommandTraits<Row>::kMode; })
      .def_property_readonly_static("width", [](py::object) { return N; })
      .def("__eq__", [](const Row & a, const Row & b) { return rows_equal(a, b); })
      .def("__repr__", [cls](const Row & r) { return row_repr(cls, r); });
}

std::string header_repr(const hal::ChunkHeader & h)
{
  return "ChunkHeader(trace_id=" + std::to_string(h.trace_id) +
         ", chunk_count=" + std::to_string(h.chunk_count) +
         ", stamp_ns=" + std::to_string(h.stamp_ns) + ", frame_id='" + to_string(h.frame_id) +
         "', ee_name='" + to_string(h.ee_name) + "')";
}

void bind_header(py::module_ & m)
{
  py::class_<hal::ChunkHeader>(m, "ChunkHeader", "What every typed chunk of one trace shares.")
      .def(py::init([](std::uint64_t trace_id, std::uint8_t chunk_count, std::int64_t stamp_ns,
                       const std::string & frame_id, const std::string & ee_name) {
             hal::ChunkHeader h;
             h.trace_id = trace_id;
             h.chunk_count = chunk_count;
             h.stamp_ns = stamp_ns;
             h.frame_id = to_name(frame_id, "frame_id");
             h.ee_name = to_name(ee_name, "ee_name");
             return h;
           }),
           py::kw_only(), py::arg("trace_id") = 1, py::arg("chunk_count") = 1,
           py::arg("stamp_ns") = 0, py::arg("frame_id") = "", py::arg("ee_name") = "")
      .def_readwrite("trace_id", &hal::ChunkHeader::trace_id)
      .def_readwrite("chunk_count", &hal::ChunkHeader::chunk_count,
                     "typed chunks in the trace, 1..4")
      .def_readwrite("stamp_ns", &hal::ChunkHeader::stamp_ns)
      .def_property(
          "frame_id", [](const hal::ChunkHeader & h) { return to_string(h.frame_id); },
          [](hal::ChunkHeader & h, const std::string & s) { h.frame_id = to_name(s, "frame_id"); })
      .def_property(
          "ee_name", [](const hal::ChunkHeader & h) { return to_string(h.ee_name); },
          [](hal::ChunkHeader & h, const std::string & s) { h.ee_name = to_name(s, "ee_name"); })
      .def("__eq__", &headers_equal)
      .def("__repr__", &header_repr);
}

/// Copy a (horizon, width) array (or, for width 1, a (horizon,) array) into a chunk's rows.
template <typename Row>
void set_rows(Chunk<Row> & c, const DoubleArray & a)
{
  constexpr std::size_t n = Chunk<Row>::kWidth;
  const bool flat_ok = n == 1 && a.ndim() == 1;
  const bool empty = a.ndim() == 1 && a.size() == 0;
  if (!(flat_ok || empty || (a.ndim() == 2 && static_cast<std::size_t>(a.shape(1)) == n))) {
    throw py::value_error("rows: expected shape (horizon, " + std::to_string(n) + "), got " +
                          shape_str(a));
  }
  const std::size_t horizon = empty ? 0 : static_cast<std::size_t>(a.shape(0));
  if (horizon > hal::kMaxHorizon) {
    throw py::value_error("rows: a typed chunk holds at most " + std::to_string(hal::kMaxHorizon) +
                          " rows, got " + std::to_string(horizon));
  }
  for (std::size_t k = 0; k < horizon; ++k) {
    std::memcpy(row_values(c.rows[k]), a.data() + k * n, n * sizeof(double));
  }
  c.horizon = horizon;
}

template <typename Row>
void bind_chunk(py::module_ & m, const char * cls, const char * doc)
{
  using C = Chunk<Row>;
  constexpr std::size_t n = C::kWidth;
  py::class_<C>(m, cls, doc)
      .def(py::init<>(), "Empty chunk (horizon 0, header defaults).")
      .def(py::init([](const DoubleArray & rows, std::uint64_t trace_id, std::uint8_t chunk_count,
                       std::int64_t stamp_ns, const std::string & frame_id,
                       const std::string & ee_name) {
             C c;
             c.header.trace_id = trace_id;
             c.header.chunk_count = chunk_count;
             c.header.stamp_ns = stamp_ns;
             c.header.frame_id = to_name(frame_id, "frame_id");
             c.header.ee_name = to_name(ee_name, "ee_name");
             set_rows(c, rows);
             return c;
           }),
           py::arg("rows"), py::kw_only(), py::arg("trace_id") = 1, py::arg("chunk_count") = 1,
           py::arg("stamp_ns") = 0, py::arg("frame_id") = "", py::arg("ee_name") = "")
      .def_readwrite("header", &C::header)
      .def_property(
          "horizon", [](const C & c) { return c.horizon; },
          [](C & c, std::size_t h) {
            if (h > hal::kMaxHorizon) {
              throw py::value_error("horizon: at most " + std::to_string(hal::kMaxHorizon));
            }
            c.horizon = h;
          })
      .def_property(
          "rows",
          [](py::object self) {
            C & c = self.cast<C &>();
            return py::array_t<double>(
                {static_cast<py::ssize_t>(c.horizon), static_cast<py::ssize_t>(n)},
                {static_cast<py::ssize_t>(sizeof(Row)), static_cast<py::ssize_t>(sizeof(double))},
                row_values(c.rows[0]), self);
          },
          [](C & c, const DoubleArray & a) { set_rows(c, a); },
          "(horizon, width) numpy view of the valid rows; assigning sets rows and horizon")
      .def(
          "row",
          [](const C & c, std::size_t k) {
            if (k >= c.horizon) {
              throw py::index_error("row " + std::to_string(k) + " of a chunk with horizon " +
                                    std::to_string(c.horizon));
            }
            return c.rows[k];
          },
          py::arg("k"))
      .def_property_readonly_static("mode", [](py::object) { return C::kMode; })
      .def_property_readonly_static("width", [](py::object) { return n; })
      .def("__eq__",
           [](const C & a, const C & b) {
             if (!headers_equal(a.header, b.header) || a.horizon != b.horizon) {
               return false;
             }
             for (std::size_t k = 0; k < a.horizon; ++k) {
               if (!rows_equal(a.rows[k], b.rows[k])) {
                 return false;
               }
             }
             return true;
           })
      .def("__repr__", [cls](const C & c) {
        return std::string(cls) + "(horizon=" + std::to_string(c.horizon) + ", " +
               header_repr(c.header) + ")";
      });
}

}  // namespace

void bind_commands(py::module_ & m)
{
  py::enum_<hal::Mode> modes(m, "Mode",
                             "Control surfaces; values are the legacy control_mode codes.");
  for (const auto & c : hal::action_chunk::kAll) {
    modes.value(c.name, static_cast<hal::Mode>(c.value));  // ActionChunk.msg's constants
  }
  m.def("mode_name", &hal::mode_name, py::arg("mode"));

  py::enum_<hal::DropReason> reasons(m, "DropReason",
                                     "Why a chunk was refused (indexes HalStatus.dropped).");
  for (const auto & c : hal::drop_event::kAll) {
    reasons.value(c.name, static_cast<hal::DropReason>(c.value));  // DropEvent.msg's constants
  }
  m.def("drop_reason_name", &hal::drop_reason_name, py::arg("reason"));

  m.attr("MODE_COUNT") = hal::kModeCount;
  m.attr("MAX_HORIZON") = hal::kMaxHorizon;
  m.attr("MAX_CHUNKS_PER_TRACE") = hal::kMaxChunksPerTrace;
  m.attr("MAX_NAME_LENGTH") = hal::kMaxNameLength;
  m.attr("DROP_REASON_COUNT") = hal::kDropReasonCount;

  bind_array_row<hal::JointPositions7, 7>(m, "JointPositions7", &hal::JointPositions7::q, "q",
                                          "Arm targets panda_joint1..7 [rad].");
  bind_array_row<hal::JointPositions10, 10>(
      m, "JointPositions10", &hal::JointPositions10::q, "q",
      "base_x [m], base_y [m], base_yaw [rad], panda_joint1..7 [rad].");
  bind_array_row<hal::JointPositions11, 11>(
      m, "JointPositions11", &hal::JointPositions11::q, "q",
      "JointPositions10 followed by the panda_gripper opening [m].");
  bind_array_row<hal::CartesianDelta, 6>(
      m, "CartesianDelta", &hal::CartesianDelta::delta, "delta",
      "OSC_POSE delta (dx, dy, dz, ax, ay, az), normalized [-1, 1], arm-mount frame.");
  bind_array_row<hal::BodyTwist, 6>(
      m, "BodyTwist", &hal::BodyTwist::twist, "twist",
      "Base twist (vx, vy, vz [m/s], wx, wy, wz [rad/s]), base frame; planar: vz = wx = wy = 0.");
  py::class_<hal::GripperPosition>(m, "GripperPosition", "Gripper opening [m], 0 = closed.")
      .def(py::init<>())
      .def(py::init([](double opening) { return hal::GripperPosition{opening}; }),
           py::arg("opening"))
      .def_readwrite("opening", &hal::GripperPosition::opening)
      .def_property_readonly_static("mode", [](py::object) { return hal::Mode::kGripperPosition; })
      .def_property_readonly_static("width", [](py::object) { return std::size_t{1}; })
      .def("__eq__", [](const hal::GripperPosition & a,
                        const hal::GripperPosition & b) { return a.opening == b.opening; })
      .def("__repr__", [](const hal::GripperPosition & g) {
        return "GripperPosition(" + py::repr(py::float_(g.opening)).cast<std::string>() + ")";
      });

  bind_header(m);
  bind_chunk<hal::JointPositions7>(m, "JointPositionChunk7", "JOINT_POSITION chunk, 7-wide rows.");
  bind_chunk<hal::JointPositions10>(m, "JointPositionChunk10",
                                    "JOINT_POSITION chunk, 10-wide rows.");
  bind_chunk<hal::JointPositions11>(m, "JointPositionChunk11",
                                    "JOINT_POSITION chunk, 11-wide rows.");
  bind_chunk<hal::CartesianDelta>(m, "CartesianDeltaChunk", "CARTESIAN_DELTA chunk.");
  bind_chunk<hal::GripperPosition>(m, "GripperPositionChunk", "GRIPPER_POSITION chunk.");
  bind_chunk<hal::BodyTwist>(m, "BodyTwistChunk", "BODY_TWIST chunk.");
}

}  // namespace openral::bindings
