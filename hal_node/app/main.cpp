// panda_mobile_hal: the HAL node executable. Parses flags, builds one HalNode, runs it until
// SIGINT/SIGTERM, --duration, or the exit of the process --exit-with names.

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <pthread.h>
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>

#include <string>
#include <utility>

#include "openral_hal/camera_plan.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_hal/node/backend_factory.hpp"
#include "openral_hal/node/hal_node.hpp"
#include "openral_hal/node/malloc_policy.hpp"
#include "openral_hal/node/realtime.hpp"
#include "openral_hal/node/version.hpp"

#include "default_paths.hpp"

namespace
{

using namespace openral::hal;

/// Whether the process that owns this node (--exit-with) is gone: it was the parent and this
/// process has been handed to another, or no process has its id. A policy that dies (SIGKILL,
/// abort) so leaves no node behind to answer the next run that reserves its domain.
class OwnerWatch
{
public:
  explicit OwnerWatch(pid_t owner) : owner_(owner), parent_(getppid()) {}
  [[nodiscard]] bool gone() const
  {
    if (owner_ <= 0) return false;
    if (owner_ == parent_ && getppid() != parent_) return true;
    return kill(owner_, 0) != 0 && errno == ESRCH;
  }

private:
  pid_t owner_;
  pid_t parent_;
};

/// Builds the node, runs it until its duration ends, SIGINT/SIGTERM arrives or its owner exits;
/// stops it cleanly.
int run(const std::string & config_file, const NodeOverrides & overrides, pid_t owner)
{
  const OwnerWatch watch(owner);
  if (watch.gone()) {
    spdlog::warn("--exit-with {}: that process is gone already; not starting", owner);
    return 0;
  }
  // Signals are taken synchronously by this thread only; block them before any thread (ours or
  // Cyclone's) exists, so a SIGTERM during start-up is also a clean stop.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  NodeConfig config = NodeConfig::load(config_file, overrides);
  if (config.lockstep) {
    // Before any thread exists, so that every one (Cyclone's too) inherits it; a tick thread
    // with --rt-priority still takes SCHED_FIFO.
    const RealtimeResult batch = set_batch_scheduling();
    if (batch.ok) {
      spdlog::debug("lockstep: {} for every thread (they do not preempt the policy)",
                    batch.message);
    } else {
      spdlog::warn("lockstep: {}", batch.message);
    }
  }
  config.fallback_cyclone_config = openral::hal::app::kLoopbackCycloneConfig;
  config.robosuite_scene = openral::hal::app::kRobosuiteScene;
  HalNode node(std::move(config));
  node.configure();
  node.activate();
  const timespec poll{0, 50000000};
  while (!node.finished()) {
    const int sig = sigtimedwait(&signals, nullptr, &poll);
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::info("signal {}: stopping", sig);
      break;
    }
    if (watch.gone()) {
      spdlog::warn("process {} (--exit-with) exited: stopping", owner);
      break;
    }
  }
  node.deactivate();
  node.log_summary();
  return 0;
}

}  // namespace

int main(int argc, char ** argv)
{
  // Before anything allocates much, and before any thread exists (malloc_policy.hpp says why).
  const MallocPolicyResult malloc_policy = apply_malloc_policy();
  std::string config_file = openral::hal::app::kDefaultNodeConfig;
  NodeOverrides o;
  std::string log_level{"info"};
  CLI::App app{
      "panda_mobile HAL node: typed DDS chunks in, one physics step per tick, ROS 2 joint states "
      "out"};
  app.set_version_flag("--version", version_text(),
                       "print the version, git revision and DDS library, then exit");
  app.add_option("--config", config_file, "node config file (node.yaml)")->check(CLI::ExistingFile);
  app.add_option("--backend", o.backend, backend_names_text() + " (overrides the config)")
      ->check(CLI::IsMember(std::vector<std::string>(kBackendNames.begin(), kBackendNames.end())));
  app.add_option("--layout", o.layout, "env action layout name (overrides the config)");
  app.add_option("--rate", o.rate_hz, "tick rate [Hz] (overrides the config)")
      ->check(CLI::Range(0.1, 10000.0));
  app.add_option("--domain", o.domain, "DDS domain id (overrides the config)")
      ->check(CLI::Range(0, 230));
  app.add_option("--namespace", o.node_namespace,
                 "ROS 2 namespace of every topic, e.g. /robot1 (overrides the config)");
  app.add_option("--duration", o.duration_s,
                 "stop after this many seconds of ticks (0 = until signalled)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rt-priority", o.realtime.priority,
                 "SCHED_FIFO priority for the tick thread (1..99)")
      ->check(CLI::Range(1, 99));
  app.add_flag("--lock-memory", o.realtime.lock_memory, "mlockall the process");
  app.add_option("--cpu", o.realtime.cpu, "pin the tick thread to this CPU")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--spin-us", o.realtime.spin_us,
                 "busy-wait the last N us before each tick deadline (CPU for wake-up lateness; 0 = "
                 "sleep only)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--cpu-dma-latency-us", o.realtime.cpu_dma_latency_us,
                 "hold /dev/cpu_dma_latency at N us while running: idle CPUs wake within N us (0 = "
                 "they poll; needs root)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--require-rt", o.realtime.require,
               "fail instead of warning when a real-time option cannot be applied");
  app.add_option("--enclave", o.enclave,
                 "SROS2 enclave (default /panda_mobile_hal; ROS_SECURITY_ENCLAVE_OVERRIDE wins)");
  app.add_flag("--lockstep", o.lockstep,
               "sim backends: tick when the next trace is ready instead of on the wall clock");
  app.add_option(
         "--lockstep-wait", o.lockstep_wait_s,
         "lockstep: wall time [s] a partial trace waits for its missing chunks (default max_wait)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lockstep-watchdog", o.lockstep_watchdog_s,
                 "lockstep: wall time [s] without a trace before a watchdog tick (base stops, arm "
                 "holds); default 0 = none, the sim waits for its policy")
      ->check(CLI::NonNegativeNumber);
  pid_t owner = 0;
  app.add_option("--exit-with", owner,
                 "stop cleanly when process PID exits (the client that started this node: if it "
                 "dies, no node is left behind)")
      ->check(CLI::PositiveNumber);
  std::string cameras;
  app.add_option("--cameras", cameras,
                 "cameras to render, a comma list of the robot description's, or none "
                 "(overrides the config)");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));
  if (malloc_policy.ok) {
    spdlog::debug("{}", malloc_policy.message);
  } else {
    spdlog::warn("{}; RSS may creep over days", malloc_policy.message);
  }
  try {
    if (app.count("--cameras") > 0) o.cameras = parse_camera_list(cameras);
    return run(config_file, o, owner);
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
