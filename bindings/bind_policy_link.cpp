/// @file
/// PolicyLink, LinkStatus, TickState and SlotInverse in Python. Every wait and every send
/// releases the GIL, so threads of one process drive several links at once; vectors come back
/// as numpy arrays, images as read-only arrays over the frame's own buffer (the one copy is
/// Cyclone's, out of the received bytes).

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "policy_link.hpp"
#include "robosuite_observation.hpp"
#include "slot_inverse.hpp"

namespace openral::bindings
{
namespace
{

template <std::size_t N, class T>
py::array_t<T> to_numpy(const std::array<T, N> & a)
{
  // Explicit strides: this pybind11's (count, ptr) constructor gives every element the first.
  return py::array_t<T>({static_cast<py::ssize_t>(N)}, {static_cast<py::ssize_t>(sizeof(T))},
                        a.data());
}

/// A read-only array over `frame`'s pixels that keeps the frame alive.
py::array image(const std::shared_ptr<const Frame> & frame)
{
  auto * owner = new std::shared_ptr<const Frame>(frame);
  py::capsule keep(owner, [](void * p) { delete static_cast<std::shared_ptr<const Frame> *>(p); });
  const Frame & f = *frame;
  const auto h = static_cast<py::ssize_t>(f.height);
  const auto w = static_cast<py::ssize_t>(f.width);
  const auto step = static_cast<py::ssize_t>(f.step);
  py::array out;
  if (f.encoding == "rgb8" && f.size >= static_cast<std::size_t>(step * h) && step >= 3 * w) {
    out = py::array(py::dtype::of<std::uint8_t>(), {h, w, py::ssize_t{3}},
                    {step, py::ssize_t{3}, py::ssize_t{1}}, f.data, keep);
  } else if (f.encoding == "32FC1" && f.size >= static_cast<std::size_t>(step * h) &&
             step >= 4 * w) {
    out = py::array(py::dtype::of<float>(), {h, w}, {step, py::ssize_t{4}}, f.data, keep);
  } else {
    throw py::value_error("image encoding '" + f.encoding + "' of " + std::to_string(w) + "x" +
                          std::to_string(h) + ", step " + std::to_string(step) +
                          ": only rgb8 and 32FC1 with whole rows are read");
  }
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

/// visit(key, member) for each of robosuite's observation vectors in its key order, the
/// object's four with `with_object`: the one list of keys both dicts below are made from.
template <class Visit>
void for_each_vector(bool with_object, Visit && visit)
{
  using O = RobosuiteObservation;
  visit("robot0_joint_pos", &O::joint_pos);
  visit("robot0_joint_pos_cos", &O::joint_pos_cos);
  visit("robot0_joint_pos_sin", &O::joint_pos_sin);
  visit("robot0_joint_vel", &O::joint_vel);
  visit("robot0_eef_pos", &O::eef_pos);
  visit("robot0_eef_quat", &O::eef_quat);
  visit("robot0_gripper_qpos", &O::gripper_qpos);
  visit("robot0_gripper_qvel", &O::gripper_qvel);
  visit("robot0_base_pos", &O::base_pos);
  visit("robot0_base_quat", &O::base_quat);
  visit("robot0_base_to_eef_pos", &O::base_to_eef_pos);
  visit("robot0_base_to_eef_quat", &O::base_to_eef_quat);
  if (!with_object) return;
  visit("obj_pos", &O::obj_pos);
  visit("obj_quat", &O::obj_quat);
  visit("obj_to_robot0_eef_pos", &O::obj_to_eef_pos);
  visit("obj_to_robot0_eef_quat", &O::obj_to_eef_quat);
}

/// robosuite's keys, the vectors as numpy arrays.
py::dict observation_dict(const RobosuiteObservation & o)
{
  py::dict d;
  for_each_vector(o.has_object, [&](const char * key, auto field) { d[key] = to_numpy(o.*field); });
  return d;
}

/// Field `field` of K observations as one (K, N) array, row i the i-th's.
template <std::size_t N>
py::array_t<double> batched_rows(const std::vector<RobosuiteObservation> & obs,
                                 std::array<double, N> RobosuiteObservation::*field)
{
  py::array_t<double> out({static_cast<py::ssize_t>(obs.size()), static_cast<py::ssize_t>(N)});
  double * p = out.mutable_data();
  for (const RobosuiteObservation & o : obs) p = std::copy_n((o.*field).data(), N, p);
  return out;
}

/// observation_dict of K ticks at once, each array with a leading K: a vector env's batch
/// without K dicts of small arrays to copy out of. All ticks with an object or none.
py::dict batched_observation(const std::vector<const TickState *> & ticks)
{
  if (ticks.empty()) throw py::value_error("batched_observation: no ticks");
  std::vector<RobosuiteObservation> obs;
  obs.reserve(ticks.size());
  for (const TickState * t : ticks) {
    if (t->has_object != ticks.front()->has_object) {
      throw py::value_error("batched_observation: ticks with and without an object");
    }
    obs.push_back(
        robosuite_observation(t->position, t->velocity, t->ee, t->has_object ? &t->obj : nullptr));
  }
  py::dict d;
  for_each_vector(obs.front().has_object,
                  [&](const char * key, auto field) { d[key] = batched_rows(obs, field); });
  return d;
}

/// The status of the tick that applied `trace_id` and that tick's state, without the GIL:
/// (status, tick or None), or None if no such status came within `timeout_s`.
py::object await_applied(PolicyLink & l, std::uint64_t trace_id, double timeout_s,
                         bool exact_images)
{
  std::optional<LinkStatus> status;
  std::optional<TickState> tick;
  {
    const py::gil_scoped_release release;
    status = l.wait_status(StatusCondition::kApplied, trace_id, timeout_s);
    if (status) tick = l.wait_tick(status->sim_time_ns, timeout_s, exact_images, 0.05);
  }
  if (!status) return py::none();
  return py::make_tuple(*status, tick ? py::cast(std::move(*tick)) : py::none());
}

/// TickState.observation: observation_dict, and the images as image().
py::dict observation(const TickState & t, const std::vector<std::string> & cameras)
{
  if (!cameras.empty() && cameras.size() != t.images.size()) {
    throw py::value_error("observation: " + std::to_string(cameras.size()) + " camera names for " +
                          std::to_string(t.images.size()) + " images");
  }
  py::dict d = observation_dict(
      robosuite_observation(t.position, t.velocity, t.ee, t.has_object ? &t.obj : nullptr));
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    d[py::str(cameras[i] + "_image")] = image(t.images[i]);
  }
  return d;
}

StatusCondition condition(const std::string & name)
{
  if (name == "any") return StatusCondition::kAny;
  if (name == "after_tick") return StatusCondition::kAfterTick;
  if (name == "applied") return StatusCondition::kApplied;
  if (name == "reset") return StatusCondition::kReset;
  if (name == "watchdog") return StatusCondition::kWatchdogHeld;
  if (name == "arrived_after") return StatusCondition::kArrivedAfter;
  throw py::value_error("condition '" + name +
                        "': expected any, after_tick, applied, reset, watchdog or arrived_after");
}

/// The action as rows of the layout's size. @throws ValueError naming the shape.
std::vector<double> action_rows(const DoubleArray & a, std::size_t size, std::size_t & n_rows)
{
  if (!(a.ndim() == 1 && static_cast<std::size_t>(a.shape(0)) == size) &&
      !(a.ndim() == 2 && static_cast<std::size_t>(a.shape(1)) == size)) {
    throw py::value_error("action of shape " + shape_str(a) + ": expected (" +
                          std::to_string(size) + ",) or (H, " + std::to_string(size) + ")");
  }
  n_rows = a.ndim() == 1 ? 1 : static_cast<std::size_t>(a.shape(0));
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::optional<std::array<double, 17>> initial_state(const py::object & state)
{
  if (state.is_none()) return std::nullopt;
  std::array<double, 17> out{};
  const py::dict d = state.cast<py::dict>();
  const auto part = [&](const char * key, std::size_t offset, std::size_t n, bool required) {
    if (!d.contains(key)) {
      if (required) throw py::value_error(std::string("initial_state: no '") + key + "'");
      return;
    }
    const auto v = d[key].cast<std::vector<double>>();
    if (v.size() != n) {
      throw py::value_error(std::string("initial_state['") + key + "']: expected " +
                            std::to_string(n) + " values, got " + std::to_string(v.size()));
    }
    std::copy(v.begin(), v.end(), out.begin() + static_cast<std::ptrdiff_t>(offset));
  };
  part("base_pose", 0, 3, false);
  part("arm_joints", 3, 7, false);
  part("object_pose", 10, 7, false);
  return out;
}

}  // namespace

void bind_policy_link(py::module_ & m)
{
  // pybind11 looks numpy's C API up once, in a function-local static whose initializer imports
  // numpy: done first from two threads (envs built side by side), one waits on the static's guard
  // holding the GIL while the other, inside the import, waits for the GIL. Look it up here, at
  // import time, under the GIL and on one thread.
  (void)py::dtype::of<std::uint64_t>();
  py::class_<InvertedRow>(m, "InvertedRow", "One action row as commands (SlotInverse.invert).")
      .def_property_readonly("cartesian",
                             [](const InvertedRow & r) { return to_numpy(r.cartesian); })
      .def_property_readonly("body_twist",
                             [](const InvertedRow & r) { return to_numpy(r.body_twist); })
      .def_readonly("gripper", &InvertedRow::gripper)
      .def_readonly("exact", &InvertedRow::exact);

  py::class_<SlotInverse>(m, "SlotInverse",
                          "The packer's exact inverse (openral_client.dispatcher's algorithm) "
                          "over a layout of the robot description.")
      .def(py::init<const hal::ActionLayout &, bool>(), py::arg("layout"),
           py::arg("check_constants") = true)
      .def(
          "invert",
          [](const SlotInverse & s, const DoubleArray & row) {
            if (row.ndim() != 1 || static_cast<std::size_t>(row.size()) != s.size()) {
              throw py::value_error("row of shape " + shape_str(row) + ": expected (" +
                                    std::to_string(s.size()) + ",)");
            }
            std::string error;
            const std::optional<InvertedRow> r = s.invert(row.data(), error);
            if (!r) throw py::value_error(error);
            return *r;
          },
          py::arg("row"), "Raises ValueError as the dispatcher raises DispatchError.")
      .def_property_readonly("size", &SlotInverse::size)
      .def_property_readonly("chunk_count", &SlotInverse::chunk_count);

  py::class_<JointStatesRecord>(m, "JointStatesRecord", "One joint_states of a link's history.")
      .def_readonly("stamp_ns", &JointStatesRecord::stamp_ns)
      .def_readonly("arrival_ns", &JointStatesRecord::arrival_ns)
      .def_property_readonly("position",
                             [](const JointStatesRecord & r) { return to_numpy(r.position); })
      .def_property_readonly("velocity",
                             [](const JointStatesRecord & r) { return to_numpy(r.velocity); });

  py::class_<LinkStatus>(m, "LinkStatus", "The HalStatus fields a policy reads.")
      .def_readonly("backend", &LinkStatus::backend)
      .def_readonly("physics_steps", &LinkStatus::physics_steps)
      .def_readonly("overruns", &LinkStatus::overruns)
      .def_readonly("missed_ticks", &LinkStatus::missed_ticks)
      .def_readonly("lateness_p50_ns", &LinkStatus::lateness_p50_ns)
      .def_readonly("lateness_p99_ns", &LinkStatus::lateness_p99_ns)
      .def_readonly("lateness_max_ns", &LinkStatus::lateness_max_ns)
      .def_readonly("work_p50_ns", &LinkStatus::work_p50_ns)
      .def_readonly("work_p99_ns", &LinkStatus::work_p99_ns)
      .def_readonly("work_max_ns", &LinkStatus::work_max_ns)
      .def_readonly("cmd_vel_received", &LinkStatus::cmd_vel_received)
      .def_readonly("cmd_vel_applied", &LinkStatus::cmd_vel_applied)
      .def_readonly("traces_taken", &LinkStatus::traces_taken)
      .def_readonly("rejected_actions", &LinkStatus::rejected_actions)
      .def_readonly("diverged_steps", &LinkStatus::diverged_steps)
      .def_readonly("active_source", &LinkStatus::active_source)
      .def_readonly("source_takeovers", &LinkStatus::source_takeovers)
      .def_readonly("cmd_vel_active", &LinkStatus::cmd_vel_active)
      .def_readonly("tick", &LinkStatus::tick)
      .def_readonly("sim_time_ns", &LinkStatus::sim_time_ns)
      .def_readonly("period_ns", &LinkStatus::period_ns)
      .def_readonly("received", &LinkStatus::received)
      .def_readonly("applied", &LinkStatus::applied)
      .def_readonly("pending", &LinkStatus::pending)
      .def_property_readonly("dropped", [](const LinkStatus & s) { return to_numpy(s.dropped); })
      .def_readonly("partial_flushes", &LinkStatus::partial_flushes)
      .def_readonly("publish_dropped", &LinkStatus::publish_dropped)
      .def_readonly("last_applied_trace_id", &LinkStatus::last_applied_trace_id)
      .def_readonly("trace_id", &LinkStatus::trace_id)
      .def_readonly("drop_events_lost", &LinkStatus::drop_events_lost)
      .def_readonly("watchdog_tripped", &LinkStatus::watchdog_tripped)
      .def_property_readonly("last_cartesian_delta",
                             [](const LinkStatus & s) { return to_numpy(s.last_cartesian_delta); })
      .def_readonly("cmd_vel_dropped", &LinkStatus::cmd_vel_dropped)
      .def_readonly("episode_id", &LinkStatus::episode_id)
      .def_readonly("reset_request_id", &LinkStatus::reset_request_id)
      .def_readonly("last_reset_result", &LinkStatus::last_reset_result)
      .def_readonly("resets_refused", &LinkStatus::resets_refused)
      .def_readonly("episode_start_ns", &LinkStatus::episode_start_ns)
      .def_property_readonly("phases", [](const LinkStatus & s) { return to_numpy(s.phases); })
      .def_readonly("camera_names", &LinkStatus::camera_names)
      .def_readonly("frames_rendered", &LinkStatus::frames_rendered)
      .def_readonly("frames_skipped", &LinkStatus::frames_skipped)
      .def_readonly("camera_frames_rendered", &LinkStatus::camera_frames_rendered,
                    "per camera, in camera_names' order")
      .def_readonly("camera_frames_skipped", &LinkStatus::camera_frames_skipped,
                    "per camera, in camera_names' order")
      .def_readonly("arrival_ns", &LinkStatus::arrival_ns)
      .def("conserved", &LinkStatus::conserved, "received == applied + pending + sum(dropped)");

  m.def(
      "robosuite_observation",
      [](const std::array<double, 11> & position, const std::array<double, 11> & velocity,
         const std::array<double, 7> & ee, const std::optional<std::array<double, 7>> & obj) {
        return observation_dict(
            robosuite_observation(position, velocity, ee, obj ? &*obj : nullptr));
      },
      py::arg("position"), py::arg("velocity"), py::arg("ee"), py::arg("obj") = py::none(),
      "TickState.observation's vectors from wire-order arrays (11, 11, 7 and 7 or None)");

  m.def("batched_observation", &batched_observation, py::arg("ticks"),
        "TickState.observation's vectors of K ticks (all with an object or none), each array "
        "with a leading K: row i is ticks[i].observation()'s");

  py::class_<TickState>(m, "TickState", "What the node published for one tick.")
      .def_readonly("stamp_ns", &TickState::stamp_ns)
      .def_property_readonly(
          "position", [](const TickState & t) { return to_numpy(t.position); },
          "11 joints in the description's wire order")
      .def_property_readonly("velocity", [](const TickState & t) { return to_numpy(t.velocity); })
      .def_property_readonly(
          "ee", [](const TickState & t) { return to_numpy(t.ee); },
          "x y z qx qy qz qw, world frame")
      .def_property_readonly("obj",
                             [](const TickState & t) -> py::object {
                               if (!t.has_object) return py::none();
                               return to_numpy(t.obj);
                             })
      .def_property_readonly(
          "images",
          [](const TickState & t) {
            py::list out;
            for (const auto & f : t.images) out.append(image(f));
            return out;
          },
          "one read-only array per open camera, in PolicyLink.cameras order")
      .def_readonly("stale_images", &TickState::stale_images)
      .def("observation", &observation, py::arg("cameras") = std::vector<std::string>{},
           "robosuite 1.5 PandaOmron's observation dict of this tick (the keys and values of "
           "openral_client.observation.state_observation), with `<camera>_image` for each of "
           "`cameras`, the names of this tick's images in order ([] = none)");

  py::class_<PolicyLink>(
      m, "PolicyLink",
      "A policy's connection to one node: one participant (ROS_SECURITY_* with `enclave`), the "
      "chunk writers and the reset writer, readers of joint_states, poses, status, drops and "
      "cameras. Safe to use from several Python threads at once; every wait releases the GIL.")
      .def(py::init([](int domain, const std::string & ns, const std::filesystem::path & robot_yaml,
                       const std::string & layout, const std::string & enclave,
                       bool check_constants, std::size_t keep, bool history) {
             LinkOptions o;
             o.history = history;
             o.domain = domain;
             o.ns = ns;
             o.robot_yaml = robot_yaml;
             o.layout = layout;
             o.enclave = enclave;
             o.check_constants = check_constants;
             o.keep = keep;
             // Only the participant's start-up without the GIL: pybind11 registers the new
             // instance after this returns, in its own tables, which only the GIL guards (a
             // call_guard over the whole init raced other threads' objects and corrupted them).
             const py::gil_scoped_release release;
             return std::make_unique<PolicyLink>(o);
           }),
           py::arg("domain"), py::arg("namespace") = "/", py::arg("robot_yaml"),
           py::arg("layout") = "", py::arg("enclave") = "/policy",
           py::arg("check_constants") = true, py::arg("keep") = 8, py::arg("history") = false)
      .def("close", &PolicyLink::close, py::call_guard<py::gil_scoped_release>())
      .def("wait_matched", &PolicyLink::wait_matched, py::arg("timeout"),
           py::call_guard<py::gil_scoped_release>(),
           "True once every chunk writer matches a node's reader.")
      .def("open_cameras", &PolicyLink::open_cameras, py::arg("names"),
           py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("cameras", &PolicyLink::camera_names)
      .def_property_readonly("frames_received", &PolicyLink::frames_received,
                             "frames taken per open camera (each stamp once), in cameras' order")
      .def_property_readonly("refused", &PolicyLink::refused,
                             "DDS topics whose writer the enclave's permissions refused")
      .def_property_readonly("action_size", [](const PolicyLink & l) { return l.inverse().size(); })
      .def_property_readonly("domain", &PolicyLink::domain)
      .def_property_readonly("namespace", &PolicyLink::ns)
      .def(
          "send",
          [](PolicyLink & l, const DoubleArray & action, std::uint64_t trace_id) {
            std::size_t n_rows = 0;
            const std::vector<double> rows = action_rows(action, l.inverse().size(), n_rows);
            std::string error;
            bool ok = false;
            {
              const py::gil_scoped_release release;
              ok = l.send(rows.data(), n_rows, trace_id, error);
            }
            if (!ok) throw py::value_error(error);
          },
          py::arg("action"), py::arg("trace_id"),
          "Write one trace from a flat action of the layout ((size,) or (H, size) rows). "
          "Raises ValueError as the dispatcher raises DispatchError.")
      .def(
          "send_reset",
          [](PolicyLink & l, std::uint64_t request_id, std::uint64_t seed,
             const py::object & state) {
            const std::optional<std::array<double, 17>> s = initial_state(state);
            const py::gil_scoped_release release;
            return l.send_reset(request_id, seed, s ? &*s : nullptr);
          },
          py::arg("request_id"), py::arg("seed"), py::arg("initial_state") = py::none(),
          "initial_state: {'base_pose': 3, 'arm_joints': 7, 'object_pose': 7} or None (seeded).")
      .def(
          "wait_status",
          [](PolicyLink & l, const std::string & cond, std::uint64_t value, double timeout) {
            const StatusCondition c = condition(cond);
            const py::gil_scoped_release release;
            return l.wait_status(c, value, timeout);
          },
          py::arg("condition") = "any", py::arg("value") = 0, py::arg("timeout") = 1.0,
          "The newest status meeting the condition (any, after_tick: tick > value, applied: "
          "last_applied_trace_id >= value, reset: reset_request_id >= value, watchdog, "
          "arrived_after: arrival_ns > value, a later sample whatever its tick), or None.")
      .def("wait_tick", &PolicyLink::wait_tick, py::arg("stamp_ns"), py::arg("timeout"),
           py::arg("exact_images") = true, py::arg("image_grace") = 0.05,
           py::call_guard<py::gil_scoped_release>(),
           "The tick at stamp_ns (state, and an image per camera), or None.")
      .def(
          "step",
          [](PolicyLink & l, const DoubleArray & action, std::uint64_t trace_id, double timeout,
             bool exact_images) -> py::object {
            std::size_t n_rows = 0;
            const std::vector<double> rows = action_rows(action, l.inverse().size(), n_rows);
            std::string error;
            bool sent = false;
            {
              const py::gil_scoped_release release;
              sent = l.send(rows.data(), n_rows, trace_id, error);
            }
            if (!sent) throw py::value_error(error);
            return await_applied(l, trace_id, timeout, exact_images);
          },
          py::arg("action"), py::arg("trace_id"), py::arg("timeout"),
          py::arg("exact_images") = true,
          "send, then the status of the tick that applied the trace and that tick's state: "
          "(status, tick or None), or None if no such status came within timeout.")
      .def("await_applied", &await_applied, py::arg("trace_id"), py::arg("timeout"),
           py::arg("exact_images") = true,
           "step()'s waits alone, for a trace sent already: (status, tick or None), or None if "
           "no status of the tick that applied it came within timeout.")
      .def_property_readonly("status", &PolicyLink::status)
      .def_property_readonly("has_object", &PolicyLink::has_object)
      .def("take_history", &PolicyLink::take_history,
           "history=True: (statuses, joint_states records) since the last call, in arrival order.")
      .def(
          "take_drops",
          [](PolicyLink & l) {
            py::list out;
            for (const LinkDrop & d : l.take_drops()) {
              out.append(py::make_tuple(d.tick, d.trace_id, d.mode, d.reason));
            }
            return out;
          },
          "(tick, trace_id, mode, reason) of every drop event since the last call.")
      .def_property(
          "recording", &PolicyLink::recording, [](PolicyLink & l, bool on) { l.set_recording(on); },
          "Keep every sample's CDR (and the chunks sent) for take_recorded().")
      .def(
          "take_recorded",
          [](PolicyLink & l) {
            py::list out;
            for (const RecordedSample & r : l.take_recorded()) {
              out.append(py::make_tuple(
                  r.key, r.stamp_ns, r.tick,
                  py::bytes(reinterpret_cast<const char *>(r.cdr.data()), r.cdr.size())));
            }
            return out;
          },
          "(key, stamp_ns, tick, cdr bytes) in arrival order since the last call.");
}

}  // namespace openral::bindings
