/// @file
/// The trace-id accumulator from Python: offer typed chunks, resolve ticks, read counters and
/// drop events — the same class the node's tick runs.

#include <pybind11/stl.h>

#include <vector>

#include "bindings.hpp"
#include "openral_hal/accumulator.hpp"

namespace openral::bindings
{

void bind_accumulator(py::module_ & m)
{
  using hal::Accumulator;
  using hal::AccumulatorConfig;
  using hal::AccumulatorCounters;

  py::class_<AccumulatorConfig>(m, "AccumulatorConfig", "Accumulator limits, in ticks.")
      .def(py::init([](std::uint32_t max_wait_ticks, std::uint32_t cmd_vel_timeout_ticks,
                       std::uint32_t command_timeout_ticks, std::size_t pending_capacity) {
             AccumulatorConfig c;
             c.max_wait_ticks = max_wait_ticks;
             c.cmd_vel_timeout_ticks = cmd_vel_timeout_ticks;
             c.command_timeout_ticks = command_timeout_ticks;
             c.pending_capacity = pending_capacity;
             return c;
           }),
           py::kw_only(), py::arg("max_wait_ticks") = 1, py::arg("cmd_vel_timeout_ticks") = 10,
           py::arg("command_timeout_ticks") = 20, py::arg("pending_capacity") = 8)
      .def_readwrite("max_wait_ticks", &AccumulatorConfig::max_wait_ticks)
      .def_readwrite("cmd_vel_timeout_ticks", &AccumulatorConfig::cmd_vel_timeout_ticks)
      .def_readwrite("command_timeout_ticks", &AccumulatorConfig::command_timeout_ticks)
      .def_readwrite("pending_capacity", &AccumulatorConfig::pending_capacity);

  py::class_<AccumulatorCounters>(m, "AccumulatorCounters",
                                  "received == applied + pending + sum(dropped)")
      .def_readonly("received", &AccumulatorCounters::received)
      .def_readonly("applied", &AccumulatorCounters::applied)
      .def_readonly("pending", &AccumulatorCounters::pending)
      .def_property_readonly(
          "dropped",
          [](const AccumulatorCounters & c) {
            return std::vector<std::uint64_t>(c.dropped.begin(), c.dropped.end());
          },
          "per DropReason value")
      .def(
          "dropped_for",
          [](const AccumulatorCounters & c, hal::DropReason r) {
            return c.dropped[static_cast<std::size_t>(r)];
          },
          py::arg("reason"))
      .def_readonly("partial_flushes", &AccumulatorCounters::partial_flushes)
      .def_readonly("traces_taken", &AccumulatorCounters::traces_taken)
      .def_property_readonly("cmd_vel_received",
                             [](const AccumulatorCounters & c) { return c.cmd_vel.received; })
      .def_property_readonly("cmd_vel_applied",
                             [](const AccumulatorCounters & c) { return c.cmd_vel.applied; })
      .def_property_readonly("cmd_vel_dropped",
                             [](const AccumulatorCounters & c) {
                               return std::vector<std::uint64_t>(c.cmd_vel.dropped.begin(),
                                                                 c.cmd_vel.dropped.end());
                             })
      .def_readonly("drop_events_lost", &AccumulatorCounters::drop_events_lost)
      .def_readonly("last_applied_trace_id", &AccumulatorCounters::last_applied_trace_id)
      .def("conserved", &AccumulatorCounters::conserved);

  py::class_<Accumulator>(m, "Accumulator",
                          "Trace-id accumulator (docs/design.md §5); time is the tick index.")
      .def(py::init<const AccumulatorConfig &>(), py::arg("config") = AccumulatorConfig{})
      .def("offer", &Accumulator::offer, py::arg("chunk"),
           "Take in a validated typed chunk this tick.")
      .def("refuse", &Accumulator::refuse, py::arg("refusal"), "Account a decoder refusal.")
      .def("lost_to_full_queue", &Accumulator::lost_to_full_queue, py::arg("count"))
      .def(
          "offer_cmd_vel",
          [](Accumulator & a, double vx, double vy, double wz) {
            hal::BodyTwist t;
            t.twist[0] = vx;
            t.twist[1] = vy;
            t.twist[5] = wz;
            a.offer_cmd_vel(t);
          },
          py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("wz") = 0.0)
      .def("begin_episode", &Accumulator::begin_episode,
           "An episode reset: pending chunks dropped EPISODE_RESET, held targets forgotten.")
      .def("resolve", &Accumulator::resolve,
           "Resolve this tick's TickCommand and advance one tick.")
      .def(
          "drain_drops",
          [](Accumulator & a) {
            std::vector<hal::Refusal> out;
            a.drain_drops([&out](const hal::Refusal & r) { out.push_back(r); });
            return out;
          },
          "Drop events since the last drain (list of Refusal).")
      .def_property_readonly("counters", &Accumulator::counters)
      .def_property_readonly("tick", &Accumulator::tick)
      .def_property_readonly("cmd_vel_active", &Accumulator::cmd_vel_active)
      .def_property_readonly("watchdog_expired", &Accumulator::watchdog_expired)
      .def_property_readonly("pending_traces", &Accumulator::pending_traces);
}

}  // namespace openral::bindings
