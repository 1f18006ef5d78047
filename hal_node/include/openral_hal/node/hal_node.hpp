#ifndef OPENRAL_HAL__NODE__HAL_NODE_HPP_
#define OPENRAL_HAL__NODE__HAL_NODE_HPP_

/// @file
/// The whole node, owned by one object with the steps of a ROS 2 managed node:
///   configure()  robot description, backend, channels, tick loop, DDS entities; the cameras'
///                render thread, which must own its GL context from creation (idle until the
///                first tick);
///   activate()   the output, input and tick threads, in that order;
///   deactivate() stops them in reverse order (tick, input, output: the publisher drains last);
///   shutdown()   deactivate(), then destroys every part in reverse order of creation.
/// The destructor shuts down. None of it is tick-safe: this is the setup around the tick.

#include <atomic>
#include <cstdint>
#include <future>
#include <memory>
#include <thread>

#include "openral_hal/node/dds_qos.hpp"
#include "openral_hal/node/node_config.hpp"
#include "openral_hal/node/realtime.hpp"
#include "openral_hal/robot_description.hpp"
#include "openral_sim/backend.hpp"

namespace openral::hal
{

struct Channels;
class CameraFeed;
class CameraPublisher;
class CommandReader;
class DdsGraph;
class ResetReader;
class StatePublisher;
class TickLoop;
struct TickRecord;

class HalNode
{
public:
  enum class State : std::uint8_t
  {
    kUnconfigured,
    kInactive,
    kActive,
    kFinalized
  };

  explicit HalNode(NodeConfig config);
  ~HalNode();
  HalNode(const HalNode &) = delete;
  HalNode & operator=(const HalNode &) = delete;

  /// Builds every part; applies the process-wide real-time options and checks the tick thread's
  /// before any DDS entity exists, so a --require-rt failure never joins the domain.
  /// @throws ConfigError (bad config, model, keystore), RealtimeError (--require-rt), or
  /// std::logic_error unless unconfigured.
  void configure();
  /// Starts the threads; ticks until max_ticks or deactivate(). A node runs one activation.
  /// @throws RealtimeError if the tick thread's options fail under --require-rt, std::logic_error
  /// unless configured and never activated.
  void activate();
  /// Stops and joins the threads. Idempotent.
  void deactivate() noexcept;
  /// Deactivates and destroys every part. Idempotent.
  void shutdown() noexcept;

  State state() const noexcept { return state_; }
  /// The tick loop has run its max_ticks (always false for an unbounded run).
  bool finished() const noexcept { return tick_done_.load(std::memory_order_acquire); }
  const NodeConfig & config() const noexcept { return config_; }
  /// The tick loop's newest record; read it only while inactive (after deactivate()).
  const TickRecord & last_record() const;
  /// Logs the run's summary (ticks, sim time, conservation) from last_record().
  void log_summary() const;

private:
  void start_tick_thread();
  /// The cameras config_ selects: validated, then rendered unless the backend cannot.
  void start_cameras();

  NodeConfig config_;
  State state_{State::kUnconfigured};
  bool activated_once_{false};
  std::unique_ptr<RobotDescription> description_;
  std::unique_ptr<sim::Backend> backend_;
  CpuWakeupLatency cpu_wakeup_;
  std::unique_ptr<Channels> channels_;
  std::unique_ptr<TickLoop> loop_;
  QosPtr participant_qos_;
  /// The domain made with the fallback loopback config when CYCLONEDDS_URI is unset (0: none).
  dds_entity_t domain_{0};
  std::unique_ptr<DdsGraph> graph_;
  std::unique_ptr<CommandReader> reader_;
  std::unique_ptr<ResetReader> resets_;
  std::unique_ptr<StatePublisher> publisher_;
  std::unique_ptr<CameraFeed> camera_feed_;
  std::unique_ptr<CameraPublisher> cameras_;  ///< its render thread lives configure → shutdown
  std::atomic<bool> stop_{false};
  std::atomic<bool> tick_done_{false};
  std::thread state_publisher_thread_;
  std::thread command_reader_thread_;
  std::thread tick_thread_;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__HAL_NODE_HPP_
