#include "policy_link.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <thread>

#include "openral_hal/config_error.hpp"
#include "openral_hal/node/dds_qos.hpp"
#include "openral_hal/node/participant_security.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_hal/ros_names.hpp"
#include "openral_msgs/topics.hpp"
#include "sensor_msgs/msg/Image.h"

namespace openral::bindings
{
namespace
{

using Clock = std::chrono::steady_clock;

std::int64_t monotonic_ns()
{
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

std::int64_t stamp_ns(const builtin_interfaces_msg_dds__Time_ & t)
{
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + t.nanosec;
}

dds_entity_t must(dds_entity_t e, const std::string & what)
{
  if (e < 0) {
    throw std::runtime_error("policy link: " + what + ": " + dds_strretcode(e));
  }
  return e;
}

/// The link's domain: CYCLONEDDS_URI's configuration (the loopback-only file), with no writer
/// linger. Cyclone keeps a deleted reliable writer with unacknowledged samples alive for up to
/// WriterLingerDuration (1 s), and the node acknowledges the chunks only when a heartbeat asks,
/// every 100 ms: so every close waited about 0.1 s. A closing link has seen the node apply its
/// last trace; it has nothing to linger for. @return the domain's handle, or 0 if this process
/// has the domain already (another link or client: its configuration stays). Setup, not tick-safe.
dds_entity_t create_domain_without_linger(int domain)
{
  const char * uri = std::getenv("CYCLONEDDS_URI");
  const std::string config =
      std::string(uri != nullptr ? uri : "") +
      ",<Internal><WriterLingerDuration>0 s</WriterLingerDuration></Internal>";
  const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain), config.c_str());
  if (d == DDS_RETCODE_PRECONDITION_NOT_MET) return 0;
  return must(d, "domain " + std::to_string(domain) + " (CYCLONEDDS_URI " +
                     (uri != nullptr ? uri : "unset") + ")");
}

Clock::time_point deadline_after(double seconds)
{
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::max(0.0, seconds)));
}

bool meets(const LinkStatus & s, StatusCondition c, std::uint64_t value)
{
  switch (c) {
    case StatusCondition::kAny:
      return true;
    case StatusCondition::kAfterTick:
      return s.tick > value;
    case StatusCondition::kApplied:
      return s.last_applied_trace_id >= value;
    case StatusCondition::kReset:
      return s.reset_request_id >= value;
    case StatusCondition::kWatchdogHeld:
      return s.watchdog_tripped;
    case StatusCondition::kArrivedAfter:
      return s.arrival_ns > 0 && static_cast<std::uint64_t>(s.arrival_ns) > value;
  }
  return false;
}

LinkStatus to_status(const openral_msgs_msg_dds__HalStatus_ & m)
{
  LinkStatus s;
  s.backend = m.backend ? m.backend : "";
  s.tick = m.tick;
  s.physics_steps = m.physics_steps;
  s.overruns = m.overruns;
  s.missed_ticks = m.missed_ticks;
  s.lateness_p50_ns = m.lateness_p50_ns;
  s.lateness_p99_ns = m.lateness_p99_ns;
  s.lateness_max_ns = m.lateness_max_ns;
  s.work_p50_ns = m.work_p50_ns;
  s.work_p99_ns = m.work_p99_ns;
  s.work_max_ns = m.work_max_ns;
  s.cmd_vel_received = m.cmd_vel_received;
  s.cmd_vel_applied = m.cmd_vel_applied;
  s.traces_taken = m.traces_taken;
  s.rejected_actions = m.rejected_actions;
  s.diverged_steps = m.diverged_steps;
  s.active_source = m.active_source;
  s.source_takeovers = m.source_takeovers;
  s.cmd_vel_active = m.cmd_vel_active;
  s.sim_time_ns = m.sim_time_ns;
  s.period_ns = m.period_ns;
  s.received = m.received;
  s.applied = m.applied;
  s.pending = m.pending;
  std::copy(std::begin(m.dropped), std::end(m.dropped), s.dropped.begin());
  s.partial_flushes = m.partial_flushes;
  s.publish_dropped = m.publish_dropped;
  s.last_applied_trace_id = m.last_applied_trace_id;
  s.trace_id = m.trace_id;
  s.drop_events_lost = m.drop_events_lost;
  s.watchdog_tripped = m.watchdog_tripped;
  std::copy(std::begin(m.last_cartesian_delta), std::end(m.last_cartesian_delta),
            s.last_cartesian_delta.begin());
  for (const std::uint64_t n : m.cmd_vel_dropped) s.cmd_vel_dropped += n;
  s.episode_id = m.episode_id;
  s.reset_request_id = m.reset_request_id;
  s.last_reset_result = m.last_reset_result;
  s.resets_refused = m.resets_refused;
  s.episode_start_ns = m.episode_start_ns;
  s.phases = {
      m.tick_deadline_ns, m.tick_start_ns,    m.input_queued_ns,       m.step_start_ns,
      m.step_end_ns,      m.record_queued_ns, m.joint_states_write_ns, m.joint_states_written_ns};
  for (std::uint32_t i = 0; i < m.camera_names._length; ++i) {
    s.camera_names.emplace_back(m.camera_names._buffer[i] ? m.camera_names._buffer[i] : "");
  }
  for (std::uint32_t i = 0; i < m.frames_rendered._length; ++i) {
    s.frames_rendered += m.frames_rendered._buffer[i];
    s.camera_frames_rendered.push_back(m.frames_rendered._buffer[i]);
  }
  for (std::uint32_t i = 0; i < m.frames_skipped._length; ++i) {
    s.frames_skipped += m.frames_skipped._buffer[i];
    s.camera_frames_skipped.push_back(m.frames_skipped._buffer[i]);
  }
  return s;
}

std::array<double, 7> to_pose(const geometry_msgs_msg_dds__PoseStamped_ & m)
{
  const auto & p = m.pose.position;
  const auto & q = m.pose.orientation;
  return {p.x, p.y, p.z, q.x, q.y, q.z, q.w};
}

// Decode a serialized sample into a zeroed `T` (Cyclone allocates its strings and sequences),
// hand it to `use`, free what it allocated.
template <class T, class F>
void with_sample(ddsi_serdata * sd, const dds_topic_descriptor_t & desc, F && use)
{
  T sample{};
  if (ddsi_serdata_to_sample(sd, &sample, nullptr, nullptr)) use(sample);
  dds_sample_free(&sample, &desc, DDS_FREE_CONTENTS);
}

extern "C" void link_on_data(dds_entity_t reader, void * arg)
{
  auto * slot = static_cast<PolicyLink::ReaderSlot *>(arg);
  if (slot->ready.load(std::memory_order_acquire)) slot->link->on_data(reader, *slot);
}

extern "C" void link_on_matched(dds_entity_t, const dds_subscription_matched_status_t status,
                                void * arg)
{
  auto * slot = static_cast<PolicyLink::ReaderSlot *>(arg);
  if (status.current_count > 0 && slot->ready.load(std::memory_order_acquire)) {
    slot->link->on_object_writer_matched();
  }
}

char kFrameId[] = "base_link";
char kEeName[] = "panda_hand";

}  // namespace

bool LinkStatus::conserved() const noexcept
{
  std::uint64_t sum = 0;
  for (const std::uint64_t n : dropped) sum += n;
  return received == applied + pending + sum;
}

Frame::~Frame() { dds_free(data); }

PolicyLink::PolicyLink(const LinkOptions & options)
    : options_(options), ns_(hal::normalize_namespace(options.ns)), inverse_([&] {
        const hal::RobotDescription d = hal::RobotDescription::load(options.robot_yaml);
        for (const hal::JointSpec & j : d.joints) joint_order_.push_back(j.name);
        return SlotInverse(d.layout(options.layout), options.check_constants);
      }())
{
  if (joint_order_.size() != hal::kJointCount) {
    throw hal::ConfigError(options.robot_yaml.string() + ": joints: the link reads " +
                           std::to_string(hal::kJointCount) + " joints, the description has " +
                           std::to_string(joint_order_.size()));
  }
  const hal::QosPtr pqos = hal::participant_qos_from_environment(options.enclave);
  owned_domain_ = create_domain_without_linger(options.domain);
  try {
    participant_ = must(
        dds_create_participant(static_cast<dds_domainid_t>(options.domain), pqos.get(), nullptr),
        "participant on domain " + std::to_string(options.domain));
    const hal::QosPtr cmd = hal::make_qos(options.command_depth);
    const auto writer = [&](const dds_topic_descriptor_t * d, const char * ros_name,
                            const dds_qos_t * base) {
      const std::string name = hal::dds_topic_name(ns_, ros_name);
      const dds_entity_t topic = dds_create_topic(participant_, d, name.c_str(), nullptr, nullptr);
      const hal::QosPtr q = hal::with_type_hash(base, d);
      const dds_entity_t w =
          topic == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY
              ? topic
              : dds_create_writer(participant_, must(topic, name), q.get(), nullptr);
      if (w == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
        refused_.push_back(name);  // the enclave's permissions: this link cannot write it
        return dds_entity_t{0};
      }
      return must(w, "writer " + name);
    };
    w_cartesian_ = writer(&openral_msgs_msg_dds__CartesianDeltaChunk__desc, topics::kCartesianDelta,
                          cmd.get());
    w_gripper_ = writer(&openral_msgs_msg_dds__GripperPositionChunk__desc, topics::kGripperPosition,
                        cmd.get());
    w_twist_ = writer(&openral_msgs_msg_dds__BodyTwistChunk__desc, topics::kBodyTwist, cmd.get());
    const hal::QosPtr reset = hal::make_qos(8);
    w_reset_ = writer(&openral_msgs_msg_dds__ResetRequest__desc, topics::kReset, reset.get());
    // Readers last: their listeners may run as soon as they exist.
    const auto reader = [&](Output o, const dds_topic_descriptor_t * d, const char * ros_name,
                            const char * key) {
      make_reader(d, ros_name, add_slot(o, 0, key), 64);
    };
    reader(Output::kJointStates, &sensor_msgs_msg_dds__JointState__desc, topics::kJointStates,
           "joint_states");
    reader(Output::kEePose, &geometry_msgs_msg_dds__PoseStamped__desc, topics::kEePose, "ee_pose");
    reader(Output::kObjectPose, &geometry_msgs_msg_dds__PoseStamped__desc, topics::kObjectPose,
           "object_pose");
    reader(Output::kDrops, &openral_msgs_msg_dds__DropEvent__desc, topics::kDrops, "drops");
    // Status last, as the node makes its status writer last: the node matches our readers in
    // the order we made them, so a status it sends us means it sends the tick's poses too.
    reader(Output::kStatus, &openral_msgs_msg_dds__HalStatus__desc, topics::kStatus, "status");
  } catch (...) {
    close();
    throw;
  }
}

PolicyLink::~PolicyLink() { close(); }

void PolicyLink::close()
{
  dds_entity_t dp = 0;
  dds_entity_t domain = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::swap(dp, participant_);
    std::swap(domain, owned_domain_);
  }
  // Deleting the participant waits for listeners in progress (they take mutex_: not held here).
  if (dp > 0) dds_delete(dp);
  arrived_.notify_all();
  // A domain this link made goes with it, unless other participants of this process joined it
  // since (deleting it would delete them): it then stays until the process exits.
  if (domain > 0 && dds_get_children(domain, nullptr, 0) == 0) dds_delete(domain);
}

PolicyLink::ReaderSlot * PolicyLink::add_slot(Output output, std::size_t index,
                                              const std::string & key)
{
  auto slot = std::make_unique<ReaderSlot>();
  slot->link = this;
  slot->output = output;
  slot->index = index;
  slot->key = key;
  slot->ready.store(true, std::memory_order_release);
  slots_.push_back(std::move(slot));
  return slots_.back().get();
}

dds_entity_t PolicyLink::make_reader(const dds_topic_descriptor_t * type, const std::string & ros,
                                     ReaderSlot * slot, std::int32_t depth)
{
  const std::string name = hal::dds_topic_name(ns_, ros);
  const dds_entity_t topic =
      must(dds_create_topic(participant_, type, name.c_str(), nullptr, nullptr), name);
  const hal::QosPtr base = hal::make_qos(depth);
  const hal::QosPtr q = hal::with_type_hash(base.get(), type);
  dds_listener_t * l = dds_create_listener(slot);
  dds_lset_data_available(l, link_on_data);
  if (slot->output == Output::kObjectPose) dds_lset_subscription_matched(l, link_on_matched);
  const dds_entity_t r = dds_create_reader(participant_, topic, q.get(), l);
  dds_delete_listener(l);
  return must(r, "reader " + name);
}

template <class T>
void PolicyLink::keep(std::map<std::int64_t, T> & store, std::int64_t stamp, T value)
{
  store[stamp] = std::move(value);
  while (store.size() > options_.keep) store.erase(store.begin());
}

void PolicyLink::record_locked(const std::string & key, std::int64_t stamp, std::uint64_t tick,
                               ddsi_serdata * sd)
{
  RecordedSample r{key, stamp, tick, {}};
  r.cdr.resize(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, r.cdr.size(), r.cdr.data());
  recorded_.push_back(std::move(r));
}

void PolicyLink::on_data(dds_entity_t reader, const ReaderSlot & slot)
{
  constexpr std::uint32_t kBatch = 16;
  ddsi_serdata * sds[kBatch];
  dds_sample_info_t infos[kBatch];
  const std::int64_t now = monotonic_ns();
  bool any = false;
  for (;;) {
    const dds_return_t n = dds_takecdr(reader, sds, kBatch, infos, DDS_ANY_STATE);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      ddsi_serdata * sd = sds[i];
      if (!infos[i].valid_data) {
        ddsi_serdata_unref(sd);
        continue;
      }
      any = true;
      switch (slot.output) {
        case Output::kJointStates:
          with_sample<sensor_msgs_msg_dds__JointState_>(
              sd, sensor_msgs_msg_dds__JointState__desc, [&](const auto & m) {
                Joints j;
                for (std::uint32_t k = 0; k < m.name._length; ++k) {
                  const char * name = m.name._buffer[k];
                  for (std::size_t w = 0; w < joint_order_.size() && name; ++w) {
                    if (joint_order_[w] != name) continue;
                    if (k < m.position._length) j.position[w] = m.position._buffer[k];
                    if (k < m.velocity._length) j.velocity[w] = m.velocity._buffer[k];
                    break;
                  }
                }
                const std::int64_t stamp = stamp_ns(m.header.stamp);
                const std::lock_guard<std::mutex> lock(mutex_);
                if (options_.history) js_history_.push_back({stamp, now, j.position, j.velocity});
                keep(joints_, stamp, j);
                if (recording_) record_locked(slot.key, stamp, 0, sd);
              });
          break;
        case Output::kEePose:
        case Output::kObjectPose:
          with_sample<geometry_msgs_msg_dds__PoseStamped_>(
              sd, geometry_msgs_msg_dds__PoseStamped__desc, [&](const auto & m) {
                const std::int64_t stamp = stamp_ns(m.header.stamp);
                const std::lock_guard<std::mutex> lock(mutex_);
                if (slot.output == Output::kEePose) {
                  keep(ee_, stamp, Pose7{to_pose(m)});
                } else {  // has_object_ is set already: its writer matched first
                  keep(obj_, stamp, Pose7{to_pose(m)});
                }
                if (recording_) record_locked(slot.key, stamp, 0, sd);
              });
          break;
        case Output::kStatus:
          with_sample<openral_msgs_msg_dds__HalStatus_>(
              sd, openral_msgs_msg_dds__HalStatus__desc, [&](const auto & m) {
                LinkStatus s = to_status(m);
                s.arrival_ns = now;
                const std::lock_guard<std::mutex> lock(mutex_);
                const bool newer = !status_ || s.tick > status_->tick;
                if (recording_ && newer) record_locked(slot.key, s.sim_time_ns, s.tick, sd);
                if (options_.history) status_history_.push_back(s);
                if (!status_ || s.tick >= status_->tick) status_ = std::move(s);
              });
          break;
        case Output::kDrops:
          with_sample<openral_msgs_msg_dds__DropEvent_>(
              sd, openral_msgs_msg_dds__DropEvent__desc, [&](const auto & m) {
                const std::lock_guard<std::mutex> lock(mutex_);
                if (drops_.size() < 4096) drops_.push_back({m.tick, m.trace_id, m.mode, m.reason});
              });
          break;
        case Output::kImage: {
          // The pixels stay in the buffer Cyclone deserialized them into: the frame owns it.
          auto frame = std::make_shared<Frame>();
          with_sample<sensor_msgs_msg_dds__Image_>(sd, sensor_msgs_msg_dds__Image__desc,
                                                   [&](auto & m) {
                                                     frame->stamp_ns = stamp_ns(m.header.stamp);
                                                     frame->height = m.height;
                                                     frame->width = m.width;
                                                     frame->step = m.step;
                                                     frame->encoding = m.encoding ? m.encoding : "";
                                                     frame->data = m.data._buffer;
                                                     frame->size = m.data._length;
                                                     m.data._buffer = nullptr;  // now the frame's
                                                     m.data._length = m.data._maximum = 0;
                                                   });
          const std::lock_guard<std::mutex> lock(mutex_);
          if (slot.index < frames_.size()) {
            const std::int64_t stamp = frame->stamp_ns;
            auto & store = frames_[slot.index];
            // A re-sent frame counts once.
            if (store.emplace(stamp, std::move(frame)).second) ++frames_received_[slot.index];
            while (store.size() > options_.keep) store.erase(store.begin());
            if (recording_) record_locked(slot.key, stamp, 0, sd);
          }
          break;
        }
        case Output::kChunk: {
          const std::lock_guard<std::mutex> lock(mutex_);
          // Local delivery keeps the write order: the front stamp is this chunk's.
          auto & stamps = chunk_stamps_[slot.index];
          const std::int64_t stamp = stamps.empty() ? 0 : stamps.front();
          if (!stamps.empty()) stamps.pop_front();
          if (recording_) record_locked(slot.key, stamp, 0, sd);
          break;
        }
      }
      ddsi_serdata_unref(sd);
    }
    if (static_cast<std::uint32_t>(n) < kBatch) break;
  }
  // A tick's joint_states and poses come before its status: a waiter for the status (the step
  // path) is not woken by them, only one waiting for the tick's state is.
  const bool state = slot.output == Output::kJointStates || slot.output == Output::kEePose ||
                     slot.output == Output::kObjectPose;
  if (any && (!state || tick_waiters_.load(std::memory_order_relaxed) > 0)) arrived_.notify_all();
}

bool PolicyLink::wait_matched(double timeout_s)
{
  const auto end = deadline_after(timeout_s);
  for (;;) {
    bool all = true;
    for (const dds_entity_t w : {w_cartesian_, w_gripper_, w_twist_}) {
      if (w == 0) continue;  // refused by the permissions
      dds_publication_matched_status_t m{};
      all =
          all && dds_get_publication_matched_status(w, &m) == DDS_RETCODE_OK && m.current_count > 0;
    }
    if (all) return true;
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void PolicyLink::open_cameras(const std::vector<std::string> & names)
{
  const std::lock_guard<std::mutex> setup(setup_mutex_);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!cameras_.empty() || names.empty()) return;
    cameras_ = names;
    frames_.resize(names.size());
    frames_received_.assign(names.size(), 0);
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string key = "camera/" + names[i];
    make_reader(&sensor_msgs_msg_dds__Image__desc, key + "/image_raw",
                add_slot(Output::kImage, i, key), 4);
  }
}

std::vector<std::string> PolicyLink::camera_names() const
{
  const std::lock_guard<std::mutex> lock(mutex_);
  return cameras_;
}

std::vector<std::uint64_t> PolicyLink::frames_received() const
{
  const std::lock_guard<std::mutex> lock(mutex_);
  return frames_received_;
}

bool PolicyLink::send(const double * rows, std::size_t n_rows, std::uint64_t trace_id,
                      std::string & error)
{
  constexpr std::size_t kMaxRows = 64;
  if (n_rows < 1 || n_rows > kMaxRows) {
    error = std::to_string(n_rows) + " rows: a trace holds 1.." + std::to_string(kMaxRows);
    return false;
  }
  std::array<openral_msgs_msg_dds__CartesianDeltaRow_, kMaxRows> cart{};
  std::array<openral_msgs_msg_dds__BodyTwistRow_, kMaxRows> twist{};
  std::array<double, kMaxRows> opening{};
  for (std::size_t k = 0; k < n_rows; ++k) {
    const std::optional<InvertedRow> r = inverse_.invert(rows + k * inverse_.size(), error);
    if (!r) return false;
    std::copy(r->cartesian.begin(), r->cartesian.end(), cart[k].delta);
    std::copy(r->body_twist.begin(), r->body_twist.end(), twist[k].twist);
    opening[k] = r->gripper;
  }
  const auto n = static_cast<std::uint32_t>(n_rows);
  const std::int64_t wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
  openral_msgs_msg_dds__ChunkHeader_ h{};
  h.trace_id = trace_id;
  h.chunk_count = static_cast<std::uint8_t>(inverse_.chunk_count());
  h.stamp.sec = static_cast<std::int32_t>(wall / 1000000000LL);
  h.stamp.nanosec = static_cast<std::uint32_t>(wall % 1000000000LL);
  h.frame_id = kFrameId;
  h.ee_name = kEeName;
  const auto write = [&](dds_entity_t w, const void * sample) {
    if (w == 0) {
      error = "this enclave's permissions refused the link a chunk writer (PolicyLink.refused)";
      return false;
    }
    dds_return_t rc;
    while ((rc = dds_write(w, sample)) == DDS_RETCODE_TIMEOUT) {
    }
    if (rc != DDS_RETCODE_OK) error = std::string("dds_write: ") + dds_strretcode(rc);
    return rc == DDS_RETCODE_OK;
  };
  const std::lock_guard<std::mutex> lock(write_mutex_);
  {
    // A recorded chunk's bag stamp: the newest tick when it was sent.
    const std::lock_guard<std::mutex> state(mutex_);
    if (chunk_readers_) {
      const std::int64_t seen = status_ ? status_->sim_time_ns : 0;
      const std::array<bool, 3> sent{inverse_.has_cartesian(), inverse_.has_gripper(),
                                     inverse_.has_body_twist()};
      for (std::size_t i = 0; i < 3; ++i) {
        if (sent[i] && chunk_stamps_[i].size() < 1024) chunk_stamps_[i].push_back(seen);
      }
    }
  }
  // The Python client's order: cartesian, gripper, body twist.
  if (inverse_.has_cartesian()) {
    openral_msgs_msg_dds__CartesianDeltaChunk_ c{h, {n, n, cart.data(), false}};
    c.header.seq = ++seq_[0];
    if (!write(w_cartesian_, &c)) return false;
  }
  if (inverse_.has_gripper()) {
    openral_msgs_msg_dds__GripperPositionChunk_ g{h, {n, n, opening.data(), false}};
    g.header.seq = ++seq_[1];
    if (!write(w_gripper_, &g)) return false;
  }
  if (inverse_.has_body_twist()) {
    openral_msgs_msg_dds__BodyTwistChunk_ b{h, {n, n, twist.data(), false}};
    b.header.seq = ++seq_[2];
    if (!write(w_twist_, &b)) return false;
  }
  return true;
}

bool PolicyLink::send_reset(std::uint64_t request_id, std::uint64_t seed,
                            const std::array<double, 17> * initial)
{
  openral_msgs_msg_dds__ResetRequest_ r{};
  r.request_id = request_id;
  r.seed = seed;
  r.has_initial_state = initial != nullptr;
  if (initial) {
    std::copy(initial->begin(), initial->begin() + 3, r.base_pose);
    std::copy(initial->begin() + 3, initial->begin() + 10, r.arm_joints);
    std::copy(initial->begin() + 10, initial->end(), r.object_pose);
  }
  const std::lock_guard<std::mutex> lock(write_mutex_);
  return w_reset_ != 0 && dds_write(w_reset_, &r) == DDS_RETCODE_OK;
}

std::optional<LinkStatus> PolicyLink::wait_status(StatusCondition condition, std::uint64_t value,
                                                  double timeout_s)
{
  std::unique_lock<std::mutex> lock(mutex_);
  const bool ok = arrived_.wait_until(lock, deadline_after(timeout_s),
                                      [&] { return status_ && meets(*status_, condition, value); });
  if (!ok) return std::nullopt;
  return status_;
}

void PolicyLink::on_object_writer_matched()
{
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    has_object_ = true;
  }
  arrived_.notify_all();
}

bool PolicyLink::tick_ready_locked(std::int64_t stamp) const
{
  return joints_.count(stamp) && ee_.count(stamp) && (!has_object_ || obj_.count(stamp));
}

std::optional<TickState> PolicyLink::wait_tick(std::int64_t stamp, double timeout_s,
                                               bool exact_images, double image_grace_s)
{
  const auto end = deadline_after(timeout_s);
  std::unique_lock<std::mutex> lock(mutex_);
  // Counted under the lock: a listener that stores the awaited sample after this check takes
  // the lock to do so, so it sees the count and notifies.
  tick_waiters_.fetch_add(1, std::memory_order_relaxed);
  const bool ready = arrived_.wait_until(lock, end, [&] { return tick_ready_locked(stamp); });
  tick_waiters_.fetch_sub(1, std::memory_order_relaxed);
  if (!ready) return std::nullopt;
  TickState t;
  t.stamp_ns = stamp;
  const Joints & j = joints_.at(stamp);
  t.position = j.position;
  t.velocity = j.velocity;
  t.ee = ee_.at(stamp).v;
  t.has_object = has_object_;
  if (has_object_) t.obj = obj_.at(stamp).v;
  const auto image_end = exact_images ? end : std::min(end, deadline_after(image_grace_s));
  for (std::size_t c = 0; c < frames_.size(); ++c) {
    auto & store = frames_[c];
    if (arrived_.wait_until(lock, image_end, [&] { return store.count(stamp) > 0; })) {
      t.images.push_back(store.at(stamp));
      continue;
    }
    auto older = store.upper_bound(stamp);
    if (exact_images || older == store.begin()) return std::nullopt;
    ++t.stale_images;
    t.images.push_back(std::prev(older)->second);
  }
  return t;
}

std::optional<LinkStatus> PolicyLink::status() const
{
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

bool PolicyLink::has_object() const
{
  const std::lock_guard<std::mutex> lock(mutex_);
  return has_object_;
}

std::pair<std::vector<LinkStatus>, std::vector<JointStatesRecord>> PolicyLink::take_history()
{
  const std::lock_guard<std::mutex> lock(mutex_);
  std::pair<std::vector<LinkStatus>, std::vector<JointStatesRecord>> out;
  out.first.swap(status_history_);
  out.second.swap(js_history_);
  return out;
}

std::vector<LinkDrop> PolicyLink::take_drops()
{
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<LinkDrop> out;
  out.swap(drops_);
  return out;
}

void PolicyLink::set_recording(bool on)
{
  bool make_chunk_readers = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    recording_ = on;
    if (!on) recorded_.clear();
    make_chunk_readers = on && !chunk_readers_;
    chunk_readers_ = chunk_readers_ || on;
  }
  if (!make_chunk_readers) return;
  const std::lock_guard<std::mutex> setup(setup_mutex_);
  // What this link sends, read back from its own writers: the bag gets the chunks' CDR as the
  // node receives it. Permissions that forbid a policy to subscribe leave the chunks out.
  const struct
  {
    const dds_topic_descriptor_t * type;
    const char * ros;
    const char * key;
  } chunks[] = {
      {&openral_msgs_msg_dds__CartesianDeltaChunk__desc, topics::kCartesianDelta,
       "cartesian_delta"},
      {&openral_msgs_msg_dds__GripperPositionChunk__desc, topics::kGripperPosition,
       "gripper_position"},
      {&openral_msgs_msg_dds__BodyTwistChunk__desc, topics::kBodyTwist, "body_twist"},
  };
  for (std::size_t i = 0; i < 3; ++i) {
    const auto & c = chunks[i];
    ReaderSlot * slot = add_slot(Output::kChunk, i, c.key);
    try {
      make_reader(c.type, c.ros, slot, 64);
    } catch (const std::runtime_error &) {
      slots_.pop_back();
    }
  }
}

bool PolicyLink::recording() const
{
  const std::lock_guard<std::mutex> lock(mutex_);
  return recording_;
}

std::vector<RecordedSample> PolicyLink::take_recorded()
{
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<RecordedSample> out;
  out.swap(recorded_);
  return out;
}

}  // namespace openral::bindings
