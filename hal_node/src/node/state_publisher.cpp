#include "openral_hal/node/state_publisher.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

#include "geometry_msgs/msg/PoseStamped.h"
#include "openral_hal/deadline_timer.hpp"
#include "openral_hal/node/stop_slice.hpp"
#include "openral_msgs/msg/DropEvent.h"
#include "openral_msgs/msg/HalStatus.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "sensor_msgs/msg/JointState.h"

namespace openral::hal
{
namespace
{

builtin_interfaces_msg_dds__Time_ to_time(std::int64_t ns)
{
  builtin_interfaces_msg_dds__Time_ t{};
  t.sec = static_cast<std::int32_t>(ns / 1000000000LL);
  t.nanosec = static_cast<std::uint32_t>(ns % 1000000000LL);
  return t;
}

template <std::size_t N>
dds_sequence_double view(const std::array<double, N> & a)
{
  dds_sequence_double s{};
  s._maximum = s._length = static_cast<std::uint32_t>(N);
  s._buffer = const_cast<double *>(a.data());
  s._release = false;
  return s;
}

char kWorld[] = "world";
char kNoFrame[] = "";

std_msgs_msg_dds__Header_ header_at(std::int64_t ns, char * frame_id)
{
  std_msgs_msg_dds__Header_ h{};
  h.stamp = to_time(ns);
  h.frame_id = frame_id;
  return h;
}

void write_pose(dds_entity_t writer, std::int64_t stamp_ns, const std::array<double, 3> & p,
                const std::array<double, 4> & q)
{
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header = header_at(stamp_ns, kWorld);
  m.pose.position = {p[0], p[1], p[2]};
  m.pose.orientation = {q[0], q[1], q[2], q[3]};
  (void)dds_write(writer, &m);
}

}  // namespace

StatePublisher::StatePublisher(const DdsGraph & graph, const RobotDescription & description,
                               Channels & channels, std::string backend_name,
                               std::int64_t period_ns)
    : graph_(graph),
      channels_(channels),
      backend_(std::move(backend_name)),
      period_ns_(period_ns),
      record_(std::make_unique<TickRecord>()),
      last_(std::make_unique<TickRecord>())
{
  for (std::size_t i = 0; i < kJointCount; ++i) {
    names_[i] = description.joints[i].name;
    name_ptrs_[i] = names_[i].data();
  }
}

void StatePublisher::set_cameras(const CameraFeed * feed, std::vector<std::string> names,
                                 std::vector<double> rates_hz)
{
  if (rates_hz.size() != names.size())
    throw std::invalid_argument("StatePublisher::set_cameras: one rate per camera name");
  camera_rates_hz_ = std::move(rates_hz);
  cameras_ = feed;
  camera_names_ = std::move(names);
  camera_name_ptrs_.clear();
  for (std::string & n : camera_names_) camera_name_ptrs_.push_back(n.data());
  frames_rendered_.assign(camera_names_.size(), 0);
  frames_skipped_.assign(camera_names_.size(), 0);
}

void StatePublisher::publish_joint_states(TickRecord & rec)
{
  const sim::Snapshot & s = rec.snapshot;
  sensor_msgs_msg_dds__JointState_ js{};
  js.header = header_at(s.sim_time_ns, kNoFrame);
  js.name._maximum = js.name._length = kJointCount;
  js.name._buffer = name_ptrs_.data();
  js.position = view(s.position);
  js.velocity = view(s.velocity);
  js.effort = view(s.effort);
  rec.phases.joint_states_write_ns = monotonic_now_ns();
  (void)dds_write(graph_.joint_states, &js);
  rec.phases.joint_states_written_ns = monotonic_now_ns();
}

void StatePublisher::publish_clock(const TickRecord & rec)
{
  rosgraph_msgs_msg_dds__Clock_ clock{};
  clock.clock = to_time(rec.snapshot.sim_time_ns);
  (void)dds_write(graph_.clock, &clock);
}

void StatePublisher::publish_poses_and_status(const TickRecord & rec)
{
  const sim::Snapshot & s = rec.snapshot;
  write_pose(graph_.ee_pose, s.sim_time_ns, s.ee_position, s.ee_orientation);
  if (s.has_object && graph_.object_pose != 0) {
    write_pose(graph_.object_pose, s.sim_time_ns, s.object_position, s.object_orientation);
  }
  if (rec.publish_status) {
    publish_status(rec);
  }
}

void StatePublisher::publish_status(const TickRecord & rec)
{
  const sim::Snapshot & s = rec.snapshot;
  openral_msgs_msg_dds__HalStatus_ st{};
  st.header = header_at(s.sim_time_ns, kNoFrame);
  st.backend = backend_.data();
  st.tick = rec.tick;
  st.sim_time_ns = s.sim_time_ns;
  st.period_ns = period_ns_;
  st.physics_steps = s.physics_steps;
  st.overruns = rec.timing.overruns;
  st.missed_ticks = rec.timing.missed_ticks;
  st.lateness_p50_ns = rec.timing.lateness_p50_ns;
  st.lateness_p99_ns = rec.timing.lateness_p99_ns;
  st.lateness_max_ns = rec.timing.lateness_max_ns;
  st.work_p50_ns = rec.timing.work_p50_ns;
  st.work_p99_ns = rec.timing.work_p99_ns;
  st.work_max_ns = rec.timing.work_max_ns;
  const AccumulatorCounters & k = rec.counters;
  st.received = k.received;
  st.applied = k.applied;
  st.pending = k.pending;
  for (std::size_t i = 0; i < kDropReasonCount; ++i) st.dropped[i] = k.dropped[i];
  st.partial_flushes = k.partial_flushes;
  st.cmd_vel_received = k.cmd_vel.received;
  st.cmd_vel_applied = k.cmd_vel.applied;
  for (std::size_t i = 0; i < kDropReasonCount; ++i) st.cmd_vel_dropped[i] = k.cmd_vel.dropped[i];
  st.publish_dropped = rec.records_lost;
  st.last_applied_trace_id = k.last_applied_trace_id;
  st.trace_id = rec.trace_id;
  st.traces_taken = k.traces_taken;
  st.rejected_actions = rec.rejected_actions;
  st.diverged_steps = rec.diverged_steps;
  st.drop_events_lost = k.drop_events_lost + rec.drop_events_lost;
  st.watchdog_tripped = rec.watchdog_tripped;
  st.cmd_vel_active = rec.cmd_vel_active;
  for (std::size_t i = 0; i < 6; ++i) st.last_cartesian_delta[i] = s.last_cartesian_delta[i];
  st.active_source = rec.active_source;
  st.source_takeovers = rec.source_takeovers;
  st.episode_id = rec.episode.episode_id;
  st.reset_request_id = rec.episode.reset_request_id;
  st.last_reset_result = static_cast<std::uint8_t>(rec.episode.last_result);
  st.resets_refused = rec.episode.resets_refused;
  st.episode_start_ns = rec.episode.episode_start_ns;
  const TickPhases & p = rec.phases;
  st.tick_deadline_ns = p.deadline_ns;
  st.tick_start_ns = p.start_ns;
  st.input_queued_ns = p.input_queued_ns;
  st.step_start_ns = p.step_start_ns;
  st.step_end_ns = p.step_end_ns;
  st.record_queued_ns = p.record_queued_ns;
  st.joint_states_write_ns = p.joint_states_write_ns;
  st.joint_states_written_ns = p.joint_states_written_ns;
  if (cameras_ != nullptr) {
    const auto count = static_cast<std::uint32_t>(camera_names_.size());
    for (std::size_t i = 0; i < camera_names_.size(); ++i) {
      frames_rendered_[i] = cameras_->rendered(i);
      frames_skipped_[i] = cameras_->skipped(i);
    }
    st.camera_names._buffer = camera_name_ptrs_.data();
    st.camera_names._length = st.camera_names._maximum = count;
    st.frames_rendered._buffer = frames_rendered_.data();
    st.frames_rendered._length = st.frames_rendered._maximum = count;
    st.frames_skipped._buffer = frames_skipped_.data();
    st.frames_skipped._length = st.frames_skipped._maximum = count;
    st.camera_rate_hz._buffer = camera_rates_hz_.data();
    st.camera_rate_hz._length = st.camera_rate_hz._maximum = count;
  }
  (void)dds_write(graph_.status, &st);
}

void StatePublisher::publish_drop(const DropRecord & d)
{
  const Refusal & r = d.refusal;
  openral_msgs_msg_dds__DropEvent_ ev{};
  ev.header = header_at(static_cast<std::int64_t>(d.tick) * period_ns_, kNoFrame);
  ev.tick = d.tick;
  ev.trace_id = r.trace_id;
  ev.mode = r.mode;
  ev.reason = static_cast<std::uint8_t>(r.reason);
  ev.reason_name = const_cast<char *>(drop_reason_name(r.reason));
  ev.expected_width = r.expected_width;
  ev.received_width = r.received_width;
  (void)dds_write(graph_.drops, &ev);

  Throttle & t = throttle_[static_cast<std::size_t>(r.reason)];
  t.pending++;
  t.last_trace = r.trace_id;
  t.expected = r.expected_width;
  t.received = r.received_width;
}

void StatePublisher::log_drops(bool force)
{
  const auto now = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < kDropReasonCount; ++i) {
    Throttle & t = throttle_[i];
    if (t.pending == 0 || (!force && now - t.last_log < std::chrono::seconds(1))) {
      continue;
    }
    spdlog::warn("dropped {} chunk(s): {} (last trace {}, expected width {}, received {})",
                 t.pending, drop_reason_name(static_cast<DropReason>(i)), t.last_trace, t.expected,
                 t.received);
    t.pending = 0;
    t.last_log = now;
  }
}

void StatePublisher::run()
{
  pthread_setname_np(pthread_self(), "hal_publish");
  DropRecord drop;
  const auto publish_drops = [&]() {
    while (channels_.drops.try_pop(drop)) {
      publish_drop(drop);
    }
  };
  const auto drain = [&]() {
    while (channels_.records.try_pop(*record_)) {
      // joint_states is what a policy waits for: it goes out before everything else, drop
      // events before the status that counts them, and the clock, which no policy waits for,
      // after the status that completes a lockstep step.
      publish_joint_states(*record_);
      publish_drops();
      publish_poses_and_status(*record_);
      publish_clock(*record_);
      ++records_published_;
      std::swap(record_, last_);
    }
    publish_drops();
  };
  while (!stop_.load(std::memory_order_acquire)) {
    (void)channels_.doorbell.wait_for(kStopSliceNs);
    drain();
    log_drops(false);
  }
  drain();
  log_drops(true);
  if (records_published_ > 0 && !last_->publish_status) {
    publish_status(*last_);  // the final status goes out whatever the status rate
  }
  // Let reliable readers have the final status before the participant goes away.
  (void)dds_wait_for_acks(graph_.status, DDS_MSECS(300));
  (void)dds_wait_for_acks(graph_.joint_states, DDS_MSECS(300));
}

}  // namespace openral::hal
