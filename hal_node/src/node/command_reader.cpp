#include "openral_hal/node/command_reader.hpp"

#include <spdlog/spdlog.h>

#include <pthread.h>

#include <ctime>
#include <stdexcept>
#include <string>

#include "geometry_msgs/msg/Twist.h"
#include "openral_hal/deadline_timer.hpp"

namespace openral::hal
{
namespace
{

constexpr int kTakeBatch = 32;
constexpr dds_attach_t kGuardAttach = -1;  ///< a reader's statuses attach as its CommandTopic

/// The mode a refused sample of `topic` is counted under (it is never decoded).
std::uint8_t topic_mode(CommandTopic topic)
{
  return topics::kCommandTopics[static_cast<int>(topic)].mode;
}

/// ROS time: the clock policy stamps are made with (see stamp_check.hpp).
std::int64_t wall_now_ns() noexcept
{
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

}  // namespace

CommandReader::CommandReader(const DdsGraph & graph, const RobotDescription & description,
                             Channels & channels, bool allow_hashless_writers,
                             const StampLimits & stamps)
    : graph_(graph),
      decoder_(description),
      stamps_(stamps),
      channels_(channels),
      event_(std::make_unique<InputEvent>()),
      writers_(graph, allow_hashless_writers)
{
  waitset_ = dds_create_waitset(graph.participant());
  guard_ = dds_create_guardcondition(graph.participant());
  try {
    attach_statuses();
    install_listeners();
  } catch (...) {
    stop();  // no listener may outlive a reader that was never built
    dds_delete(waitset_);
    dds_delete(guard_);
    throw;
  }
}

void CommandReader::attach_statuses()
{
  if (waitset_ < 0 || guard_ < 0) {
    throw std::runtime_error("DDS: cannot create the command waitset");
  }
  for (int t = 0; t < static_cast<int>(CommandTopic::kCount); ++t) {
    const dds_entity_t reader = graph_.reader(static_cast<CommandTopic>(t));
    // Reader-history loss is impossible (KEEP_ALL, DdsGraph); what DDS still reports lost is
    // counted.
    std::uint32_t mask = 0;
    if (dds_get_status_mask(reader, &mask) < 0 ||
        dds_set_status_mask(reader, mask | DDS_SAMPLE_LOST_STATUS) < 0) {
      throw std::runtime_error("DDS: cannot enable SAMPLE_LOST on command reader " +
                               std::to_string(t));
    }
    if (dds_waitset_attach(waitset_, reader, t) < 0) {
      throw std::runtime_error("DDS: cannot attach the match status of command reader " +
                               std::to_string(t));
    }
  }
  if (dds_waitset_attach(waitset_, guard_, kGuardAttach) < 0) {
    throw std::runtime_error("DDS: cannot attach the stop guard condition");
  }
}

void CommandReader::install_listeners()
{
  using ListenerPtr = std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)>;
  for (int t = 0; t < static_cast<int>(CommandTopic::kCount); ++t) {
    const auto topic = static_cast<CommandTopic>(t);
    ListenerArg & arg = listener_args_[static_cast<std::size_t>(t)];
    arg.topic = topic;
    arg.self.store(this, std::memory_order_release);
    const ListenerPtr listener(dds_create_listener(&arg), &dds_delete_listener);
    if (!listener) {
      throw std::runtime_error("DDS: cannot create the listener of command reader " +
                               std::to_string(t));
    }
    dds_lset_data_available(listener.get(), &CommandReader::on_data_available);
    if (dds_set_listener(graph_.reader(topic), listener.get()) < 0) {
      throw std::runtime_error("DDS: cannot set the listener of command reader " +
                               std::to_string(t));
    }
  }
  // A sample that arrived before its listener was set raises no callback of its own.
  const std::lock_guard<std::mutex> lock(mutex_);
  for (int t = 0; t < static_cast<int>(CommandTopic::kCount); ++t) {
    take_topic(static_cast<CommandTopic>(t));
  }
}

CommandReader::~CommandReader()
{
  stop();
  dds_delete(waitset_);
  dds_delete(guard_);
}

void CommandReader::stop() noexcept
{
  for (int t = 0; t < static_cast<int>(CommandTopic::kCount); ++t) {
    (void)dds_set_listener(graph_.reader(static_cast<CommandTopic>(t)),
                           nullptr);  // waits out a call
  }
  (void)listener_calls_.load(std::memory_order_acquire);
  stop_.store(true, std::memory_order_release);
  dds_set_guardcondition(guard_, true);
}

void CommandReader::on_data_available(dds_entity_t, void * arg)
{
  const ListenerArg & a = *static_cast<const ListenerArg *>(arg);
  CommandReader & self = *a.self.load(std::memory_order_acquire);
  try {
    const std::lock_guard<std::mutex> lock(self.mutex_);
    self.take_topic(a.topic);
  } catch (const std::exception & e) {
    // Nothing may unwind into Cyclone's C frames (they hold its delivery locks).
    spdlog::error("{}: command listener failed: {}", self.writers_.topic_name(a.topic), e.what());
  }
  self.listener_calls_.fetch_add(1, std::memory_order_release);
}

void CommandReader::push(const InputEvent & event) noexcept
{
  if (!channels_.input.try_push(event)) {
    channels_.input_lost.fetch_add(1, std::memory_order_acq_rel);
  }
  channels_.input_doorbell.ring();  // a lost event must wake a lockstep loop too: it is counted
}

bool CommandReader::lost_to_full_queue() noexcept
{
  if (channels_.input.size() < kInputQueueCapacity) {
    return false;
  }
  channels_.input_lost.fetch_add(1, std::memory_order_acq_rel);
  channels_.input_doorbell.ring();
  return true;
}

template <typename Sample, typename Handler>
void CommandReader::take_admitted(CommandTopic topic, Handler && handle)
{
  const dds_entity_t reader = graph_.reader(topic);
  void * samples[kTakeBatch] = {nullptr};
  dds_sample_info_t infos[kTakeBatch];
  dds_return_t n = 0;
  while ((n = dds_take(reader, samples, infos, kTakeBatch, kTakeBatch)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) {
        continue;
      }
      WriterRecord * writer = writers_.record(topic, infos[i].publication_handle);
      if (writers_.admits(topic, writer)) {
        handle(*static_cast<const Sample *>(samples[i]), *writer);
      } else if (topic == CommandTopic::kCmdVel) {
        refuse_cmd_vel(DropReason::kWrongType);  // teleop keeps its own counters
      } else {
        Refusal why;
        why.reason = DropReason::kWrongType;
        why.mode = topic_mode(topic);
        push(InputEvent{why});
      }
    }
    dds_return_loan(reader, samples, n);
  }
}

template <typename Sample>
void CommandReader::take_and_decode(CommandTopic topic)
{
  take_admitted<Sample>(topic, [this, topic](const Sample & sample, WriterRecord & writer) {
    if (!in_sequence(topic, sample, writer) || lost_to_full_queue()) {
      return;
    }
    Refusal why;
    SourcedChunk & sourced = event_->template emplace<SourcedChunk>();
    const AnyChunk & chunk = sourced.chunk;
    if (!decoder_.decode(sample, sourced.chunk, why)) {
      push(InputEvent{why});
    } else if (const auto late =
                   check_stamp(chunk_header(chunk).stamp_ns, wall_now_ns(), stamps_)) {
      push(InputEvent{refusal_of(chunk, *late)});
    } else {
      sourced.source = writer.source;
      sourced.queued_ns = monotonic_now_ns();
      push(*event_);
    }
  });
}

template <typename Sample>
bool CommandReader::in_sequence(CommandTopic topic, const Sample & sample, WriterRecord & writer)
{
  const SeqCheck seq = writer.next(sample.header.seq);
  switch (seq.step) {
    case SeqStep::kUnsequenced:
    case SeqStep::kInOrder:
      return true;
    case SeqStep::kGap:
      channels_.sequence_gaps.fetch_add(seq.missed, std::memory_order_acq_rel);
      if (writer.missed == seq.missed) {  // its first gap: one line per writer, not one per gap
        spdlog::warn(
            "{}: a writer of source {:#x} skipped {} chunk(s) before seq {} (overwritten in its "
            "own history?); counted "
            "SEQUENCE_GAP, later gaps of this writer silently",
            writers_.topic_name(topic), writer.source, seq.missed, sample.header.seq);
      }
      return true;
    case SeqStep::kRestart:
      spdlog::info("{}: a writer of source {:#x} restarted its count at seq {}",
                   writers_.topic_name(topic), writer.source, sample.header.seq);
      return true;
    case SeqStep::kDuplicate:
      break;
  }
  Refusal why;
  why.reason = DropReason::kDuplicate;
  why.trace_id = sample.header.trace_id;
  why.mode = topic_mode(topic);
  push(InputEvent{why});
  return false;
}

void CommandReader::on_cmd_vel(const geometry_msgs_msg_dds__Twist_ & t)
{
  CmdVel cmd;
  cmd.twist.twist = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
  Refusal why;
  cmd.accepted = decoder_.check_twist(cmd.twist, why);
  cmd.reason = why.reason;
  push_cmd_vel(cmd);
}

void CommandReader::refuse_cmd_vel(DropReason reason) noexcept
{
  CmdVel cmd;
  cmd.accepted = false;
  cmd.reason = reason;
  push_cmd_vel(cmd);
}

void CommandReader::push_cmd_vel(const CmdVel & cmd) noexcept
{
  if (!channels_.cmd_vel.try_push(cmd)) {
    channels_.cmd_vel_lost.fetch_add(1, std::memory_order_acq_rel);
  }
}

void CommandReader::on_source_status(CommandTopic topic)
{
  dds_sample_lost_status_t lost{};
  if (dds_get_sample_lost_status(graph_.reader(topic), &lost) == 0 && lost.total_count_change > 0) {
    channels_.lost_in_transit.fetch_add(static_cast<std::uint64_t>(lost.total_count_change),
                                        std::memory_order_acq_rel);
    spdlog::warn("{}: DDS reports {} sample(s) lost in transit; counted LOST_IN_TRANSIT",
                 writers_.topic_name(topic), lost.total_count_change);
  }
  writers_.on_status(topic, [this](std::uint64_t source) {
    spdlog::info(
        "command source {:#x}: all its writers are gone; another source may take over at once",
        source);
    if (!channels_.sources_gone.try_push(source)) {
      spdlog::warn(
          "command source {:#x}: the tick is behind on gone sources; a takeover waits for "
          "command_timeout",
          source);
    }
  });
  channels_.input_doorbell.ring();
}

void CommandReader::take_topic(CommandTopic topic)
{
  switch (topic) {
    case CommandTopic::kJointPosition:
      take_and_decode<openral_msgs_msg_dds__JointPositionChunk_>(topic);
      break;
    case CommandTopic::kCartesianDelta:
      take_and_decode<openral_msgs_msg_dds__CartesianDeltaChunk_>(topic);
      break;
    case CommandTopic::kGripperPosition:
      take_and_decode<openral_msgs_msg_dds__GripperPositionChunk_>(topic);
      break;
    case CommandTopic::kBodyTwist:
      take_and_decode<openral_msgs_msg_dds__BodyTwistChunk_>(topic);
      break;
    case CommandTopic::kLegacy:
      take_and_decode<openral_msgs_msg_dds__ActionChunk_>(topic);
      break;
    case CommandTopic::kCmdVel:
      take_admitted<geometry_msgs_msg_dds__Twist_>(
          topic, [this](const auto & twist, WriterRecord &) { on_cmd_vel(twist); });
      break;
    case CommandTopic::kCount:
      break;
  }
}

void CommandReader::run()
{
  pthread_setname_np(pthread_self(),
                     "hal_status");  // so per-thread CPU (top -H, flood bench) names it
  constexpr std::size_t kAttached = static_cast<std::size_t>(CommandTopic::kCount) + 1;
  dds_attach_t triggered[kAttached];
  while (!stop_.load(std::memory_order_acquire)) {
    const dds_return_t n = dds_waitset_wait(waitset_, triggered, kAttached, DDS_MSECS(200));
    for (dds_return_t i = 0; i < n; ++i) {
      if (triggered[i] != kGuardAttach) {
        const std::lock_guard<std::mutex> lock(mutex_);
        on_source_status(static_cast<CommandTopic>(triggered[i]));
      }
    }
  }
}

}  // namespace openral::hal
