#include "openral_hal/node/hal_node.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "openral_hal/camera_plan.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_hal/node/backend_factory.hpp"
#include "openral_hal/node/camera_feed.hpp"
#include "openral_hal/node/camera_publisher.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/command_reader.hpp"
#include "openral_hal/node/dds_graph.hpp"
#include "openral_hal/node/dds_library.hpp"
#include "openral_hal/node/participant_security.hpp"
#include "openral_hal/node/reset_reader.hpp"
#include "openral_hal/node/ros_discovery.hpp"
#include "openral_hal/node/state_publisher.hpp"
#include "openral_hal/node/tick_loop.hpp"
#include "openral_sim/offscreen_gl.hpp"

namespace openral::hal
{
namespace
{

/// The real-time options that belong to the tick thread itself, applied to the calling thread.
RealtimeResult apply_tick_thread_realtime(const RealtimeOptions & rt)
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

/// Logs a real-time option's outcome; a failure throws instead with --require-rt.
void report_realtime(const RealtimeResult & r, bool require)
{
  if (r.message.empty()) return;
  if (r.ok) {
    spdlog::info("real-time: {}", r.message);
  } else if (require) {
    throw RealtimeError("--require-rt: " + r.message);
  } else {
    spdlog::warn("real-time: {} (continuing without)", r.message);
  }
}

void require_state(HalNode::State actual, HalNode::State wanted, const char * step)
{
  if (actual != wanted)
    throw std::logic_error(std::string("HalNode::") + step + ": called in the wrong state");
}

}  // namespace

HalNode::HalNode(NodeConfig config) : config_(std::move(config)) {}

HalNode::~HalNode() { shutdown(); }

void HalNode::configure()
{
  require_state(state_, State::kUnconfigured, "configure");
  participant_qos_ = participant_qos_from_environment(config_.enclave);
  description_ =
      std::make_unique<RobotDescription>(RobotDescription::load(config_.robot_description));
  const ActionLayout & layout = description_->layout(config_.layout);
  backend_ = make_backend(config_.backend, *description_, config_.layout, config_.period_ns());

  const DdsLibrary dds = linked_dds_library();
  spdlog::info("DDS: {}", describe(dds));
  for (const std::string & fix : missing_dds_fixes(dds)) {
    spdlog::warn("DDS: this Cyclone DDS lacks a fix of the project's bundled build: {}", fix);
  }
  if (const auto warning = config_.horizon_warning()) {
    spdlog::warn("{}", *warning);
  }
  std::string domain_config;  // "": Cyclone reads CYCLONEDDS_URI itself
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    // Never let Cyclone fall back to its default (multicast on the external interface). The
    // fallback goes to this node's domain alone, not to the process environment.
    if (config_.fallback_cyclone_config.empty()) {
      throw ConfigError(
          "CYCLONEDDS_URI is unset and the node has no loopback-only Cyclone config to fall back "
          "to");
    }
    domain_config = "file://" + config_.fallback_cyclone_config.string();
    spdlog::info("CYCLONEDDS_URI unset: using the loopback-only config {}",
                 config_.fallback_cyclone_config.string());
  }

  const RealtimeOptions & rt = config_.realtime;
  if (rt.lock_memory) report_realtime(lock_memory(), rt.require);
  if (rt.cpu_dma_latency_us >= 0)
    report_realtime(cpu_wakeup_.request(rt.cpu_dma_latency_us), rt.require);
  if (rt.require && !kernel_is_preempt_rt()) {
    spdlog::warn(
        "--require-rt: kernel is not PREEMPT_RT; SCHED_FIFO still applies but latency is not "
        "bounded");
  }
  // The tick thread's own options, tried on a thread of the same kind before the domain is joined.
  RealtimeResult tick_rt;
  std::thread([&] { tick_rt = apply_tick_thread_realtime(rt); }).join();
  report_realtime(tick_rt, rt.require);

  start_cameras();
  channels_ = std::make_unique<Channels>();
  loop_ = std::make_unique<TickLoop>(*backend_, layout, config_.accumulator(), *channels_,
                                     config_.status_every_ticks);
  loop_->set_spin_ns(std::int64_t{rt.spin_us} * 1000);
  if (!domain_config.empty()) {
    domain_ = dds_create_domain(config_.domain, domain_config.c_str());
    if (domain_ < 0) {
      throw ConfigError("DDS: cannot create domain " + std::to_string(config_.domain) + " with " +
                        domain_config + ": " + dds_strretcode(domain_));
    }
  }
  sim::Snapshot scene;
  backend_->snapshot(scene);
  graph_ =
      std::make_unique<DdsGraph>(config_.domain, config_.command_qos_depth, config_.node_namespace,
                                 participant_qos_.get(), scene.has_object);
  reader_ = std::make_unique<CommandReader>(*graph_, *description_, *channels_,
                                            config_.allow_hashless_writers, config_.stamp_limits());
  resets_ = std::make_unique<ResetReader>(*graph_, *description_, *channels_);
  publisher_ = std::make_unique<StatePublisher>(*graph_, *description_, *channels_,
                                                backend_->name(), config_.period_ns());
  if (cameras_) {
    cameras_->create_writers(graph_->participant(), config_.node_namespace);
    loop_->set_camera_feed(camera_feed_.get());
    publisher_->set_cameras(camera_feed_.get(), cameras_->names(),
                            cameras_->published_rates_hz(config_.rate_hz));
  }
  announce_ros_node(*graph_, config_.node_name, config_.node_namespace,
                    cameras_ ? cameras_->writers() : std::vector<dds_entity_t>{});
  state_ = State::kInactive;
}

void HalNode::start_cameras()
{
  if (config_.cameras.empty()) return;
  if (backend_->visual_state_size() == 0) {
    // Checked before the plan: a backend without a scene has no cameras to be wrong about.
    spdlog::info("cameras: backend {} renders no cameras (none published)", backend_->name());
    return;
  }
  const std::vector<PlannedCamera> plan =
      plan_cameras(*description_, config_.cameras, config_.rate_hz);
  std::string names;
  for (const PlannedCamera & p : plan) names += (names.empty() ? "" : ", ") + p.spec.name;
  std::vector<std::uint32_t> every;
  for (const PlannedCamera & p : plan) every.push_back(p.every_ticks);
  camera_feed_ = std::make_unique<CameraFeed>(*backend_, every);
  std::filesystem::path scene = description_->model_path;
  if (config_.camera_render.scene == "robosuite") {
    std::error_code missing;
    if (std::filesystem::exists(config_.robosuite_scene, missing)) {
      scene = config_.robosuite_scene;
    } else {
      spdlog::warn(
          "cameras: robosuite's look is not installed ({}: scripts/fetch_robosuite_assets.sh "
          "makes it); rendering the model's own geometry",
          config_.robosuite_scene.string());
    }
  }
  spdlog::info("cameras: scene {}", scene.string());
  try {
    cameras_ = std::make_unique<CameraPublisher>(scene, plan, config_.camera_render, *camera_feed_);
  } catch (const sim::GlUnavailable & e) {
    throw ConfigError("cameras " + names + ": " + e.what() +
                      " (install Mesa's EGL or OSMesa, or run with --cameras none)");
  }
  for (const PlannedCamera & p : plan) {
    const double published = p.published_rate_hz(config_.rate_hz);
    const bool rounded = std::abs(published - p.spec.rate_hz) > 1e-9 * p.spec.rate_hz;
    spdlog::info("camera {}: {}x{} at {:.6g} Hz (every {} ticks){}{}", p.spec.name, p.spec.width,
                 p.spec.height, published, p.every_ticks, p.spec.depth ? ", with depth" : "",
                 rounded ? fmt::format(" (robot description asks {:.6g} Hz: the nearest whole "
                                       "tick interval at {:.6g} Hz)",
                                       p.spec.rate_hz, config_.rate_hz)
                         : "");
  }
  spdlog::info("cameras: rendering with {}", cameras_->gl_description());
}

void HalNode::activate()
{
  require_state(state_, State::kInactive, "activate");
  if (activated_once_)
    throw std::logic_error("HalNode::activate: a node runs one activation; configure a new one");
  activated_once_ = true;
  stop_.store(false);
  tick_done_.store(false);
  state_publisher_thread_ = std::thread([this] { publisher_->run(); });
  command_reader_thread_ = std::thread([this] { reader_->run(); });
  state_ = State::kActive;
  const std::uint64_t max_ticks = config_.max_ticks();
  spdlog::info(
      "panda_mobile_hal: backend {}, layout {}, {} Hz (period {} ns){}, domain {}, "
      "namespace {}, {}",
      backend_->name(), description_->layout(config_.layout).name, config_.rate_hz,
      config_.period_ns(),
      config_.lockstep ? " lockstep (ticks when a trace is ready; sim time only)" : "",
      config_.domain, config_.node_namespace,
      max_ticks ? std::to_string(max_ticks) + " ticks" : "until signalled");
  try {
    start_tick_thread();
  } catch (...) {
    deactivate();
    throw;
  }
}

void HalNode::start_tick_thread()
{
  std::promise<RealtimeResult> applied;
  std::future<RealtimeResult> outcome = applied.get_future();
  tick_thread_ = std::thread([this, applied = std::move(applied)]() mutable {
    // Named, as every thread of the node is, so that top -H, perf and bench/step_phases.py
    // attribute its CPU.
    pthread_setname_np(pthread_self(), "hal_tick");
    const RealtimeResult r = apply_tick_thread_realtime(config_.realtime);
    const bool refused = !r.ok && config_.realtime.require;
    applied.set_value(r);
    if (!refused && config_.lockstep) {
      loop_->run_lockstep(stop_, config_.max_ticks(), config_.lockstep_waits());
    } else if (!refused) {
      loop_->run(stop_, config_.max_ticks());
    }
    tick_done_.store(true, std::memory_order_release);
  });
  const RealtimeResult r = outcome.get();
  // configure() logged the same options' outcome; only a change of mind under --require-rt counts.
  if (!r.ok && config_.realtime.require) throw RealtimeError("--require-rt: " + r.message);
}

void HalNode::deactivate() noexcept
{
  if (state_ != State::kActive) return;
  stop_.store(true, std::memory_order_release);
  // Each thread sees its stop flag at its next wake-up; ring it now rather than wait out a
  // stop slice (a lockstep tick between traces, the publisher between records).
  channels_->input_doorbell.ring();
  if (camera_feed_) camera_feed_->wake_lockstep();
  if (tick_thread_.joinable()) tick_thread_.join();
  reader_->stop();
  resets_->stop();
  if (command_reader_thread_.joinable()) command_reader_thread_.join();
  publisher_->stop();
  channels_->doorbell.ring();
  if (state_publisher_thread_.joinable()) state_publisher_thread_.join();
  state_ = State::kInactive;
}

void HalNode::shutdown() noexcept
{
  if (state_ == State::kFinalized) return;
  deactivate();
  cameras_.reset();
  publisher_.reset();
  resets_.reset();
  reader_.reset();
  graph_.reset();
  if (domain_ > 0) (void)dds_delete(domain_);
  domain_ = 0;
  loop_.reset();
  channels_.reset();
  camera_feed_.reset();
  backend_.reset();
  description_.reset();
  participant_qos_.reset();
  state_ = State::kFinalized;
}

const TickRecord & HalNode::last_record() const
{
  if (!loop_ || state_ == State::kActive) {
    throw std::logic_error("HalNode::last_record: only while configured and inactive");
  }
  return loop_->last_record();
}

void HalNode::log_summary() const
{
  const TickRecord & last = last_record();
  const AccumulatorCounters & k = last.counters;
  const std::uint64_t dropped =
      std::accumulate(k.dropped.begin(), k.dropped.end(), std::uint64_t{0});
  spdlog::info(
      "stopped after {} ticks: sim time {:.3f} s, physics steps {}, chunks received {} applied {} "
      "pending {} dropped {}, overruns {}, conservation {}",
      last.tick, static_cast<double>(last.snapshot.sim_time_ns) * 1e-9, last.snapshot.physics_steps,
      k.received, k.applied, k.pending, dropped, last.timing.overruns,
      k.conserved() ? "ok" : "BROKEN");
}

}  // namespace openral::hal
