// panda_mobile_hal: the HAL node executable. Thin: parse flags, build the parts, run three
// threads (DDS input, real-time tick, DDS output) until SIGINT/SIGTERM or --duration.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <future>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <thread>

#include "openral_hal/config_error.hpp"
#include "openral_hal/node/backend_factory.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/command_reader.hpp"
#include "openral_hal/node/dds_graph.hpp"
#include "openral_hal/node/dds_library.hpp"
#include "openral_hal/node/node_config.hpp"
#include "openral_hal/node/participant_security.hpp"
#include "openral_hal/node/realtime.hpp"
#include "openral_hal/node/ros_discovery.hpp"
#include "openral_hal/node/state_publisher.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_hal/node/version.hpp"

namespace
{

using namespace openral::hal;

/// A real-time option that --require-rt demanded and the system refused: exit 3.
class RealtimeError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct Flags
{
  std::string config = OPENRAL_DEFAULT_NODE_CONFIG;
  std::string backend;
  std::string layout;
  double rate_hz{0.0};
  int domain{-1};
  std::optional<std::string> ros_namespace;
  double duration_s{0.0};
  RealtimeOptions realtime;
  std::string log_level{"info"};
  std::string enclave;
  bool lockstep{false};
  double lockstep_wait_s{-1.0};  ///< < 0: max_wait
};

/// Lockstep waits in wall time: for a partial trace's missing chunks `wait_s` (default max_wait,
/// itself one period by default), for any trace command_timeout. The accumulator still counts
/// max_wait in ticks, so a replay ticks exactly as the recorded run whatever the wall waits.
LockstepConfig lockstep_config(const NodeConfig & config, double wait_s)
{
  const double max_wait_s = config.max_wait_s < 0.0 ? 1.0 / config.rate_hz : config.max_wait_s;
  return {std::llround((wait_s < 0.0 ? max_wait_s : wait_s) * 1e9), std::llround(config.command_timeout_s * 1e9)};
}

/// Apply the real-time options that belong to the tick thread itself.
RealtimeResult tick_thread_realtime(const RealtimeOptions & rt)
{
  std::string notes;
  bool ok = true;
  const auto take = [&](const RealtimeResult & r) {
    ok = ok && r.ok;
    notes += (notes.empty() ? "" : "; ") + r.message;
  };
  if (rt.priority > 0) take(set_fifo_priority(rt.priority));
  if (rt.cpu >= 0) take(pin_to_cpu(rt.cpu));
  return {ok, notes};
}

/// Log a real-time option's outcome; a failure throws instead with --require-rt (exit 3).
void report_realtime(const RealtimeResult & r, bool require)
{
  if (r.ok) {
    spdlog::info("real-time: {}", r.message);
  } else if (require) {
    throw RealtimeError("--require-rt: " + r.message);
  } else {
    spdlog::warn("real-time: {} (continuing without)", r.message);
  }
}

int run(const Flags & flags)
{
  // Signals are taken synchronously by this thread only; block them before any thread (ours or
  // Cyclone's) exists, so a SIGTERM during start-up is also a clean stop.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  NodeConfig config = NodeConfig::load(flags.config);
  if (!flags.backend.empty()) config.backend = flags.backend;
  if (!flags.layout.empty()) config.layout = flags.layout;
  if (flags.rate_hz > 0.0) config.rate_hz = flags.rate_hz;
  if (flags.domain >= 0) config.domain = static_cast<std::uint32_t>(flags.domain);
  if (flags.ros_namespace) config.node_namespace = *flags.ros_namespace;
  config.duration_s = flags.duration_s;
  config.realtime = flags.realtime;
  config.validate();
  const QosPtr participant_qos = participant_qos_from_environment(flags.enclave);
  if (flags.lockstep && config.backend != "mujoco" && config.backend != "twin") {
    throw ConfigError("--lockstep: expected a sim backend (mujoco or twin), got '" + config.backend + "'");
  }

  const RobotDescription description = RobotDescription::load(config.robot_description);
  const std::int64_t period_ns = config.period_ns();
  const ActionLayout & layout = description.layout(config.layout);
  std::unique_ptr<openral::sim::Backend> backend = make_backend(config.backend, description, config.layout, period_ns);

  const DdsLibrary dds = linked_dds_library();
  spdlog::info("DDS: {}", describe(dds));
  for (const std::string & fix : missing_dds_fixes(dds)) {
    spdlog::warn("DDS: this Cyclone DDS lacks a fix of the project's bundled build: {}", fix);
  }
  if (const auto warning = config.horizon_warning()) {
    spdlog::warn("{}", *warning);
  }
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    // Never let Cyclone fall back to its default (multicast on the external interface).
    setenv("CYCLONEDDS_URI", "file://" OPENRAL_LOOPBACK_CYCLONE_CONFIG, 1);
    spdlog::info("CYCLONEDDS_URI unset: using the loopback-only config {}", OPENRAL_LOOPBACK_CYCLONE_CONFIG);
  }

  // Real-time options are applied and verified before any DDS entity exists: a --require-rt
  // failure exits 3 without ever joining the domain or printing the banner.
  if (config.realtime.lock_memory) {
    report_realtime(lock_memory(), config.realtime.require);
  }
  CpuWakeupLatency cpu_wakeup;  // held until the node exits
  if (config.realtime.cpu_dma_latency_us >= 0) {
    report_realtime(cpu_wakeup.request(config.realtime.cpu_dma_latency_us), config.realtime.require);
  }
  if (config.realtime.require && !kernel_is_preempt_rt()) {
    spdlog::warn("--require-rt: kernel is not PREEMPT_RT; SCHED_FIFO still applies but latency is not bounded");
  }

  auto channels = std::make_unique<Channels>();
  TickLoop loop(*backend, layout, config.accumulator(), *channels, config.status_every_ticks);
  loop.set_spin_ns(std::int64_t{config.realtime.spin_us} * 1000);

  std::atomic<bool> stop{false};
  std::atomic<bool> tick_done{false};
  // 0 = unbounded, so any positive duration runs at least one tick.
  const std::uint64_t max_ticks = config.duration_s > 0.0
    ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(config.duration_s * 1e9 / static_cast<double>(period_ns))))
    : 0;

  std::promise<RealtimeResult> rt_promise;
  std::future<RealtimeResult> rt_future = rt_promise.get_future();
  // The tick thread may already be SCHED_FIFO when it waits for the go: block, never spin.
  std::promise<void> go_promise;
  std::shared_future<void> go = go_promise.get_future().share();
  std::thread tick_thread([&] {
    rt_promise.set_value(tick_thread_realtime(config.realtime));
    go.wait();
    if (!stop.load() && flags.lockstep) {
      loop.run_lockstep(stop, max_ticks, lockstep_config(config, flags.lockstep_wait_s));
    } else if (!stop.load()) {
      loop.run(stop, max_ticks);
    }
    tick_done.store(true, std::memory_order_release);
  });
  const auto release_tick_thread = [&] {
    stop.store(true);
    go_promise.set_value();
    tick_thread.join();
  };

  const RealtimeResult rt = rt_future.get();
  if (!rt.message.empty()) {
    try {
      report_realtime(rt, config.realtime.require);
    } catch (const RealtimeError &) {
      release_tick_thread();
      throw;
    }
  }

  std::unique_ptr<DdsGraph> graph;
  std::unique_ptr<CommandReader> reader_ptr;
  std::unique_ptr<StatePublisher> publisher_ptr;
  try {
    graph = std::make_unique<DdsGraph>(config.domain, config.command_qos_depth, config.node_namespace, participant_qos.get());
    // Lockstep runs on sim time, and a replay re-sends recorded stamps: no wall-clock stamp check.
    const StampLimits stamps = flags.lockstep ? StampLimits{} : config.stamp_limits();
    reader_ptr = std::make_unique<CommandReader>(*graph, description, *channels, config.allow_hashless_writers, stamps);
    publisher_ptr = std::make_unique<StatePublisher>(*graph, description, *channels, backend->name(), period_ns);
    announce_ros_node(*graph, config.node_name, config.node_namespace);
  } catch (...) {
    release_tick_thread();
    throw;
  }
  CommandReader & reader = *reader_ptr;
  StatePublisher & publisher = *publisher_ptr;
  std::thread input_thread([&] { reader.run(); });
  std::thread output_thread([&] { publisher.run(); });

  spdlog::info(
    "panda_mobile_hal: backend {}, layout {}, {} Hz{}, domain {}, namespace {}, {}", backend->name(), layout.name,
    config.rate_hz, flags.lockstep ? " lockstep (ticks when a trace is ready; sim time only)" : "", config.domain,
    config.node_namespace, max_ticks ? std::to_string(max_ticks) + " ticks" : "until signalled");
  go_promise.set_value();

  const timespec poll{0, 50000000};
  while (!tick_done.load(std::memory_order_acquire)) {
    const int sig = sigtimedwait(&signals, nullptr, &poll);
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::info("signal {}: stopping", sig);
      break;
    }
  }
  stop.store(true, std::memory_order_release);
  tick_thread.join();
  reader.stop();
  input_thread.join();
  publisher.stop();
  output_thread.join();

  const TickRecord & last = loop.last_record();
  const AccumulatorCounters & k = last.counters;
  const std::uint64_t dropped = std::accumulate(k.dropped.begin(), k.dropped.end(), std::uint64_t{0});
  spdlog::info(
    "stopped after {} ticks: sim time {:.3f} s, physics steps {}, chunks received {} applied {} "
    "pending {} dropped {}, overruns {}, conservation {}",
    last.tick, static_cast<double>(last.snapshot.sim_time_ns) * 1e-9, last.snapshot.physics_steps,
    k.received, k.applied, k.pending, dropped, last.timing.overruns, k.conserved() ? "ok" : "BROKEN");
  return 0;
}

}  // namespace

int main(int argc, char ** argv)
{
  Flags flags;
  CLI::App app{"panda_mobile HAL node: typed DDS chunks in, one physics step per tick, ROS 2 joint states out"};
  app.set_version_flag("--version", version_text(), "print the version, git revision and DDS library, then exit");
  app.add_option("--config", flags.config, "node config file (node.yaml)")->check(CLI::ExistingFile);
  app.add_option("--backend", flags.backend, "mujoco | twin (overrides the config)")->check(CLI::IsMember({"mujoco", "twin"}));
  app.add_option("--layout", flags.layout, "env action layout name (overrides the config)");
  app.add_option("--rate", flags.rate_hz, "tick rate [Hz] (overrides the config)")->check(CLI::Range(0.1, 10000.0));
  app.add_option("--domain", flags.domain, "DDS domain id (overrides the config)")->check(CLI::Range(0, 230));
  app.add_option("--namespace", flags.ros_namespace, "ROS 2 namespace of every topic, e.g. /robot1 (overrides the config)");
  app.add_option("--duration", flags.duration_s, "stop after this many seconds of ticks (0 = until signalled)")->check(CLI::NonNegativeNumber);
  app.add_option("--rt-priority", flags.realtime.priority, "SCHED_FIFO priority for the tick thread (1..99)")->check(CLI::Range(1, 99));
  app.add_flag("--lock-memory", flags.realtime.lock_memory, "mlockall the process");
  app.add_option("--cpu", flags.realtime.cpu, "pin the tick thread to this CPU")->check(CLI::NonNegativeNumber);
  app.add_option("--spin-us", flags.realtime.spin_us, "busy-wait the last N us before each tick deadline (CPU for wake-up lateness; 0 = sleep only)")->check(CLI::NonNegativeNumber);
  app.add_option("--cpu-dma-latency-us", flags.realtime.cpu_dma_latency_us, "hold /dev/cpu_dma_latency at N us while running: idle CPUs wake within N us (0 = they poll; needs root)")->check(CLI::NonNegativeNumber);
  app.add_flag("--require-rt", flags.realtime.require, "fail instead of warning when a real-time option cannot be applied");
  app.add_option("--enclave", flags.enclave, "SROS2 enclave (default /panda_mobile_hal; ROS_SECURITY_ENCLAVE_OVERRIDE wins)");
  app.add_flag("--lockstep", flags.lockstep, "sim backends: tick when the next trace is ready instead of on the wall clock");
  app.add_option("--lockstep-wait", flags.lockstep_wait_s, "lockstep: wall time [s] a partial trace waits for its missing chunks (default max_wait)")->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", flags.log_level, "trace|debug|info|warn|error")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(flags.log_level));
  try {
    return run(flags);
  } catch (const ConfigError & e) {
    spdlog::error("configuration error: {}", e.what());
    return 2;
  } catch (const RealtimeError & e) {
    spdlog::error("{}", e.what());
    return 3;
  } catch (const std::exception & e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
