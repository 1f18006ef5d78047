/// @file
/// The decoder from Python: each decode_* builds the idlc-generated C sample the DDS reader
/// would hand over and calls openral::hal::Decoder on it, so Python exercises exactly the
/// node's decode path. A refusal raises openral_hal.Refused (a ValueError) carrying the reason.

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "openral_hal/decoder.hpp"
#include "openral_hal/drop_reason.hpp"

namespace openral::bindings
{
namespace
{

using hal::AnyChunk;
using hal::Decoder;
using hal::Refusal;

/// openral_hal.Refused; created once at import and owned by the module (never freed).
PyObject * g_refused_type = nullptr;

std::string refusal_message(const Refusal & r)
{
  const bool known_mode = r.mode >= 1 && r.mode <= hal::kModeCount;
  return std::string(hal::drop_reason_name(r.reason)) + ": " +
         (known_mode ? hal::mode_name(static_cast<hal::Mode>(r.mode))
                     : "mode " + std::to_string(r.mode)) +
         " chunk of trace " + std::to_string(r.trace_id) + " refused (expected width " +
         std::to_string(r.expected_width) + ", received " + std::to_string(r.received_width) + ")";
}

[[noreturn]] void raise_refused(const Refusal & r)
{
  py::object type = py::reinterpret_borrow<py::object>(g_refused_type);
  py::object exc = type(refusal_message(r));
  exc.attr("reason") = r.reason;
  exc.attr("trace_id") = r.trace_id;
  exc.attr("mode") = r.mode;
  exc.attr("expected_width") = r.expected_width;
  exc.attr("received_width") = r.received_width;
  exc.attr("refusal") = r;
  PyErr_SetObject(g_refused_type, exc.ptr());
  throw py::error_already_set();
}

/// Header fields as the wire carries them; owns the strings the C sample points at.
struct WireHeader
{
  std::uint64_t trace_id;
  std::uint8_t chunk_count;
  std::string frame_id;
  std::string ee_name;
  std::int64_t stamp_ns;

  void fill(openral_msgs_msg_dds__ChunkHeader_ & h)
  {
    h.trace_id = trace_id;
    h.chunk_count = chunk_count;
    constexpr std::int64_t kNs = 1'000'000'000;
    std::int64_t sec = stamp_ns / kNs;  // floor, so nanosec is in [0, 1e9)
    if (stamp_ns % kNs < 0) {
      --sec;
    }
    if (sec < std::numeric_limits<std::int32_t>::min() ||
        sec > std::numeric_limits<std::int32_t>::max()) {
      throw py::value_error("stamp_ns: does not fit builtin_interfaces/Time");
    }
    h.stamp.sec = static_cast<std::int32_t>(sec);
    h.stamp.nanosec = static_cast<std::uint32_t>(stamp_ns - sec * kNs);
    h.frame_id = frame_id.data();
    h.ee_name = ee_name.data();
  }
};

/// Rows given as a (n, width) array; an empty sequence ([] or shape (0,)) is zero rows.
/// A different width cannot be expressed on the per-mode topics, so it is a usage error here.
template <std::size_t N, typename WireRow>
std::vector<WireRow> wire_rows(const py::object & obj, const char * what)
{
  std::vector<WireRow> rows;
  if (obj.is_none()) {
    return rows;
  }
  const auto a = obj.cast<DoubleArray>();
  if (a.ndim() == 1 && a.size() == 0) {
    return rows;
  }
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != N) {
    throw py::value_error(std::string(what) + ": expected shape (horizon, " + std::to_string(N) +
                          "), got " + shape_str(a) +
                          " (fixed-size rows; use decode_legacy for a free-width payload)");
  }
  rows.resize(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    static_assert(sizeof(WireRow) == N * sizeof(double));
    std::memcpy(&rows[k], a.data() + k * N, N * sizeof(double));
  }
  return rows;
}

template <typename Seq, typename Elem>
void set_seq(Seq & seq, std::vector<Elem> & v)
{
  seq._maximum = static_cast<std::uint32_t>(v.size());
  seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = v.empty() ? nullptr : v.data();
  seq._release = false;
}

template <typename Sample>
AnyChunk run(const Decoder & d, const Sample & s)
{
  AnyChunk out;
  Refusal why;
  if (!d.decode(s, out, why)) {
    raise_refused(why);
  }
  return out;
}

}  // namespace

void bind_decoder(py::module_ & m)
{
  g_refused_type = PyErr_NewExceptionWithDoc(
      "openral_hal.Refused",
      "A chunk was refused by the decoder. Attributes: reason (DropReason), trace_id, mode, "
      "expected_width, received_width, refusal (Refusal).",
      PyExc_ValueError, nullptr);
  m.add_object("Refused", py::handle(g_refused_type));  // the module keeps a reference too

  py::class_<Refusal>(m, "Refusal", "A typed refusal (what the node publishes as DropEvent_).")
      .def(py::init<>())
      .def_readwrite("reason", &Refusal::reason)
      .def_readwrite("trace_id", &Refusal::trace_id)
      .def_readwrite("mode", &Refusal::mode)
      .def_readwrite("expected_width", &Refusal::expected_width)
      .def_readwrite("received_width", &Refusal::received_width)
      .def("__repr__", [](const Refusal & r) { return "Refusal(" + refusal_message(r) + ")"; });

  py::class_<Decoder>(m, "Decoder", "Wire sample -> validated typed chunk, or Refused.")
      .def(py::init<const hal::RobotDescription &>(), py::arg("description"))
      .def(
          "decode_legacy",
          [](const Decoder & d, int control_mode, std::uint32_t n_dof, const DoubleArray & data,
             std::uint64_t trace_id, std::uint8_t chunk_count, std::string frame_id,
             std::string ee_name, std::int64_t stamp_ns) {
            if (control_mode < 0 || control_mode > 255) {
              throw py::value_error("control_mode: a uint8 on the wire, got " +
                                    std::to_string(control_mode));
            }
            if (data.ndim() > 1) {
              throw py::value_error("data: the legacy payload is flat (1-D), got " +
                                    shape_str(data));
            }
            WireHeader h{trace_id, chunk_count, std::move(frame_id), std::move(ee_name), stamp_ns};
            openral_msgs_msg_dds__ActionChunk_ s{};
            h.fill(s.header);
            s.control_mode = static_cast<std::uint8_t>(control_mode);
            s.n_dof = n_dof;
            std::vector<double> values(data.data(), data.data() + data.size());
            set_seq(s.data, values);
            return run(d, s);
          },
          py::arg("control_mode"), py::arg("n_dof"), py::arg("data"), py::arg("trace_id") = 1,
          py::arg("chunk_count") = 1, py::arg("frame_id") = "", py::arg("ee_name") = "",
          py::arg("stamp_ns") = 0,
          "Decode a legacy flat ActionChunk_ (control_mode: int or Mode; data: horizon * n_dof "
          "values, row-major). @return the typed chunk. Raises Refused.")
      .def(
          "decode_joint_position",
          [](const Decoder & d, const py::object & rows7, const py::object & rows10,
             const py::object & rows11, std::uint64_t trace_id, std::uint8_t chunk_count,
             std::string frame_id, std::string ee_name, std::int64_t stamp_ns) {
            WireHeader h{trace_id, chunk_count, std::move(frame_id), std::move(ee_name), stamp_ns};
            auto r7 = wire_rows<7, openral_msgs_msg_dds__JointRow7_>(rows7, "rows7");
            auto r10 = wire_rows<10, openral_msgs_msg_dds__JointRow10_>(rows10, "rows10");
            auto r11 = wire_rows<11, openral_msgs_msg_dds__JointRow11_>(rows11, "rows11");
            openral_msgs_msg_dds__JointPositionChunk_ s{};
            h.fill(s.header);
            set_seq(s.rows7, r7);
            set_seq(s.rows10, r10);
            set_seq(s.rows11, r11);
            return run(d, s);
          },
          py::kw_only(), py::arg("rows7") = py::none(), py::arg("rows10") = py::none(),
          py::arg("rows11") = py::none(), py::arg("trace_id") = 1, py::arg("chunk_count") = 1,
          py::arg("frame_id") = "", py::arg("ee_name") = "", py::arg("stamp_ns") = 0,
          "Decode a JointPositionChunk_ (exactly one of rows7/rows10/rows11 non-empty).")
      .def(
          "decode_cartesian_delta",
          [](const Decoder & d, const py::object & rows, std::uint64_t trace_id,
             std::uint8_t chunk_count, std::string frame_id, std::string ee_name,
             std::int64_t stamp_ns) {
            WireHeader h{trace_id, chunk_count, std::move(frame_id), std::move(ee_name), stamp_ns};
            auto r = wire_rows<6, openral_msgs_msg_dds__CartesianDeltaRow_>(rows, "rows");
            openral_msgs_msg_dds__CartesianDeltaChunk_ s{};
            h.fill(s.header);
            set_seq(s.rows, r);
            return run(d, s);
          },
          py::arg("rows"), py::kw_only(), py::arg("trace_id") = 1, py::arg("chunk_count") = 1,
          py::arg("frame_id") = "", py::arg("ee_name") = "", py::arg("stamp_ns") = 0,
          "Decode a CartesianDeltaChunk_ from (horizon, 6) rows.")
      .def(
          "decode_gripper_position",
          [](const Decoder & d, const DoubleArray & openings, std::uint64_t trace_id,
             std::uint8_t chunk_count, std::string frame_id, std::string ee_name,
             std::int64_t stamp_ns) {
            if (openings.ndim() > 1) {
              throw py::value_error("openings: expected a 1-D sequence, got " +
                                    shape_str(openings));
            }
            WireHeader h{trace_id, chunk_count, std::move(frame_id), std::move(ee_name), stamp_ns};
            std::vector<double> values(openings.data(), openings.data() + openings.size());
            openral_msgs_msg_dds__GripperPositionChunk_ s{};
            h.fill(s.header);
            set_seq(s.opening, values);
            return run(d, s);
          },
          py::arg("openings"), py::kw_only(), py::arg("trace_id") = 1, py::arg("chunk_count") = 1,
          py::arg("frame_id") = "", py::arg("ee_name") = "", py::arg("stamp_ns") = 0,
          "Decode a GripperPositionChunk_ from one opening [m] per row.")
      .def(
          "decode_body_twist",
          [](const Decoder & d, const py::object & rows, std::uint64_t trace_id,
             std::uint8_t chunk_count, std::string frame_id, std::string ee_name,
             std::int64_t stamp_ns) {
            WireHeader h{trace_id, chunk_count, std::move(frame_id), std::move(ee_name), stamp_ns};
            auto r = wire_rows<6, openral_msgs_msg_dds__BodyTwistRow_>(rows, "rows");
            openral_msgs_msg_dds__BodyTwistChunk_ s{};
            h.fill(s.header);
            set_seq(s.rows, r);
            return run(d, s);
          },
          py::arg("rows"), py::kw_only(), py::arg("trace_id") = 1, py::arg("chunk_count") = 1,
          py::arg("frame_id") = "", py::arg("ee_name") = "", py::arg("stamp_ns") = 0,
          "Decode a BodyTwistChunk_ from (horizon, 6) rows.")
      .def(
          "validate",
          [](const Decoder & d, const AnyChunk & chunk) {
            Refusal why;
            if (!d.validate(chunk, why)) {
              raise_refused(why);
            }
          },
          py::arg("chunk"), "Check a typed chunk built in Python. Raises Refused.");
}

}  // namespace openral::bindings
