#include "openral_hal/node/reset_reader.hpp"

#include <spdlog/spdlog.h>

#include <memory>
#include <stdexcept>

#include "openral_msgs/msg/ResetRequest.h"

namespace openral::hal
{
namespace
{

constexpr int kTakeBatch = 8;

ResetAsk ask_of(const openral_msgs_msg_dds__ResetRequest_ & m) noexcept
{
  ResetAsk a;
  a.request_id = m.request_id;
  a.seed = m.seed;
  a.has_initial_state = m.has_initial_state;
  for (std::size_t i = 0; i < a.state.base_pose.size(); ++i) a.state.base_pose[i] = m.base_pose[i];
  for (std::size_t i = 0; i < a.state.arm.size(); ++i) a.state.arm[i] = m.arm_joints[i];
  for (std::size_t i = 0; i < a.state.object_pose.size(); ++i) {
    a.state.object_pose[i] = m.object_pose[i];
  }
  return a;
}

}  // namespace

ResetReader::ResetReader(const DdsGraph & graph, const RobotDescription & description,
                         Channels & channels)
    : graph_(graph), rules_(description), channels_(channels)
{
  self_.store(this, std::memory_order_release);
  using ListenerPtr = std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)>;
  const ListenerPtr listener(dds_create_listener(this), &dds_delete_listener);
  if (!listener) {
    throw std::runtime_error("DDS: cannot create the listener of the reset reader");
  }
  dds_lset_data_available(listener.get(), &ResetReader::on_data_available);
  if (dds_set_listener(graph_.reset, listener.get()) < 0) {
    throw std::runtime_error("DDS: cannot set the listener of the reset reader");
  }
  if (!rules_.has_ranges()) {
    spdlog::info(
        "episode reset: the robot description declares no reset ranges; only requests that "
        "carry their initial state are performed");
  }
  // A request that arrived before the listener was set raises no callback of its own.
  const std::lock_guard<std::mutex> lock(mutex_);
  take();
}

ResetReader::~ResetReader() { stop(); }

void ResetReader::stop() noexcept
{
  (void)dds_set_listener(graph_.reset, nullptr);  // waits out a call in progress
  (void)listener_calls_.load(std::memory_order_acquire);
}

void ResetReader::on_data_available(dds_entity_t, void * arg)
{
  ResetReader & self = *static_cast<ResetReader *>(arg)->self_.load(std::memory_order_acquire);
  try {
    const std::lock_guard<std::mutex> lock(self.mutex_);
    self.take();
  } catch (const std::exception & e) {
    // Nothing may unwind into Cyclone's C frames.
    spdlog::error("reset listener failed: {}", e.what());
  }
  self.listener_calls_.fetch_add(1, std::memory_order_release);
}

void ResetReader::take()
{
  void * samples[kTakeBatch] = {nullptr};
  dds_sample_info_t infos[kTakeBatch];
  dds_return_t n = 0;
  while ((n = dds_take(graph_.reset, samples, infos, kTakeBatch, kTakeBatch)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const ResetAsk ask =
          ask_of(*static_cast<const openral_msgs_msg_dds__ResetRequest_ *>(samples[i]));
      ResetOrder order;
      order.request_id = ask.request_id;
      if (const auto refused = rules_.prepare(ask, order.state)) {
        order.refused = *refused;
        spdlog::warn("reset request {}: refused {} ({})", ask.request_id,
                     reset_result::name_of(static_cast<std::uint8_t>(*refused)),
                     *refused == ResetResult::kRefusedUnsupported
                         ? "a seeded draw needs a reset: section in the robot description"
                         : "request_id 0, or a non-finite or out-of-limits initial state");
      } else {
        spdlog::info("reset request {}: {} initial state, for the tick to perform", ask.request_id,
                     ask.has_initial_state ? "explicit" : "seed " + std::to_string(ask.seed));
      }
      if (!channels_.resets.try_push(order)) {
        channels_.resets_lost.fetch_add(1, std::memory_order_acq_rel);
        spdlog::warn("reset request {}: the tick is behind on resets; refused and counted",
                     ask.request_id);
      }
      channels_.input_doorbell.ring();  // a lockstep loop waits on it
    }
    dds_return_loan(graph_.reset, samples, n);
  }
}

}  // namespace openral::hal
