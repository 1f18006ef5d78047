/// @file
/// e2e_client: end-to-end latency of the HAL node from a C++ policy on the Cyclone C API.
/// Writes one trace (CARTESIAN_DELTA + GRIPPER_POSITION + BODY_TWIST; with --chunks 1 the
/// CARTESIAN_DELTA chunk alone, a single-surface policy) every 2-3 ticks; the
/// clock stops when the rt/joint_states of the first tick that applied it arrives (the tick is
/// found through rt/openral/hal/status: trace_id, same sim-time stamp).
/// joint_states is taken in a listener (Cyclone's receive thread), status on a waitset.
/// Prints one JSON line: {"n", "sent", "p50_ms", "p99_ms", "max_ms", "rows"}; each row is one
/// measured trace [CLOCK_MONOTONIC ns]: sent, joint_states arrival, start of the tick before the
/// applying one, then the applying tick's phases from its status (TickPhases order), for
/// bench/e2e_breakdown.py.
/// Phases: a command waits for the next tick, on average T/2, and the goal's p50 counts on that
/// wait being uniform over the period. A few hundred random phases leave the median of the wait
/// itself ~T/(2 sqrt(n)) off T/2, as large as the latency being measured. So by default
/// (--phase stratified) the client reads the node's tick grid from its status (CLOCK_MONOTONIC:
/// same host) and sends trace k at grid phase frac(k * golden ratio) * T, a sequence that covers
/// the period evenly for every n; --phase random draws each gap uniformly from 2-3 periods.
/// With --flood S it instead writes traces as fast as it can for S seconds and prints
/// {"written", "written_per_s"} (chunks); the node's status tells what it took in. Flood writers
/// are KEEP_ALL (they keep every unacknowledged chunk, so the node's back-pressure slows them
/// instead of their own history overwriting), a chunk counts as written once dds_write returns
/// OK (a back-pressure timeout is retried), and the flood ends with every chunk acknowledged.
/// --flood-rate R paces the flood at R chunks/s (0 = flat out); --flood-depth D makes the flood
/// writers KEEP_LAST D instead, so they overwrite their own unacknowledged chunks: the node sees
/// the holes in each writer's header.seq (1, 2, 3, ... per writer) and counts them SEQUENCE_GAP.
///
/// Usage: e2e_client --domain N --rate HZ [--chunks 3|1] [--traces K [--phase stratified|random] |
/// --flood S [--flood-rate R]
///        [--flood-depth D]]
/// (CYCLONEDDS_URI must be set)

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds.h"
#include "openral_hal/node/dds_qos.hpp"
#include "openral_hal/ros_names.hpp"
#include "openral_msgs/topics.hpp"

namespace
{

std::int64_t now_ns()
{
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

dds_entity_t must(dds_entity_t e, const char * what)
{
  if (e < 0) {
    std::fprintf(stderr, "e2e_client: %s: %s\n", what, dds_strretcode(e));
    std::exit(1);
  }
  return e;
}

/// What the client saw of one tick's status: its sim stamp and its phases (TickPhases order).
struct TickSeen
{
  std::int64_t stamp_ns{0};
  std::array<std::int64_t, 8> phases{};
};

std::int64_t stamp_ns(const builtin_interfaces_msg_dds__Time_ & t)
{
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + t.nanosec;
}

/// joint_states arrivals, written by Cyclone's receive thread (the listener below).
struct JsArrivals
{
  std::mutex mutex;
  std::map<std::int64_t, std::int64_t> by_stamp;  // sim stamp -> arrival [ns]
};

void take_joint_states(dds_entity_t reader, void * arg)
{
  auto & js = *static_cast<JsArrivals *>(arg);
  void * buf[16] = {nullptr};
  dds_sample_info_t info[16];
  const dds_return_t n = dds_take(reader, buf, info, 16, 16);
  const std::int64_t t = now_ns();
  const std::lock_guard<std::mutex> lock(js.mutex);
  for (dds_return_t i = 0; i < n; ++i) {
    if (info[i].valid_data) {
      js.by_stamp.emplace(
          stamp_ns(static_cast<sensor_msgs_msg_dds__JointState_ *>(buf[i])->header.stamp), t);
    }
  }
  if (n > 0) dds_return_loan(reader, buf, n);
}

}  // namespace

int main(int argc, char ** argv)
{
  long domain = -1;
  double rate = 0.0;
  int traces = 400;
  double flood_s = 0.0;
  double flood_rate = 0.0;
  int flood_depth = 0;
  std::string phase_mode = "stratified";
  int chunks = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--domain")
      domain = std::strtol(argv[i + 1], nullptr, 10);
    else if (a == "--rate")
      rate = std::strtod(argv[i + 1], nullptr);
    else if (a == "--traces")
      traces = std::atoi(argv[i + 1]);
    else if (a == "--flood")
      flood_s = std::strtod(argv[i + 1], nullptr);
    else if (a == "--flood-rate")
      flood_rate = std::strtod(argv[i + 1], nullptr);
    else if (a == "--flood-depth")
      flood_depth = std::atoi(argv[i + 1]);
    else if (a == "--phase")
      phase_mode = argv[i + 1];
    else if (a == "--chunks")
      chunks = std::atoi(argv[i + 1]);
  }
  if (domain < 0 || !(rate > 0.0) || traces < 1 || std::getenv("CYCLONEDDS_URI") == nullptr ||
      (phase_mode != "stratified" && phase_mode != "random") || (chunks != 1 && chunks != 3)) {
    std::fprintf(stderr,
                 "usage: e2e_client --domain N --rate HZ [--chunks 3|1] [--traces K] [--phase "
                 "stratified|random] "
                 "(with CYCLONEDDS_URI set)\n");
    return 1;
  }
  const dds_entity_t dp = must(
      dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr), "participant");
  // The node's own profiles: KEEP_LAST 16 like a ROS 2 policy; a flood writer is KEEP_ALL (see
  // top).
  const openral::hal::QosPtr cmd_qos = openral::hal::make_qos(16);
  if (flood_s > 0.0) {
    dds_qset_history(cmd_qos.get(), flood_depth > 0 ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
                     flood_depth);
  }
  const openral::hal::QosPtr out_qos = openral::hal::make_qos(256);
  namespace topics = openral::topics;
  const auto dds_name = [](const char * ros_name) {
    return openral::hal::dds_topic_name("/", ros_name);
  };
  const auto writer = [&](const dds_topic_descriptor_t * d, const char * name) {
    const openral::hal::QosPtr q = openral::hal::with_type_hash(cmd_qos.get(), d);
    return must(dds_create_writer(dp, must(dds_create_topic(dp, d, name, nullptr, nullptr), name),
                                  q.get(), nullptr),
                name);
  };
  const auto reader = [&](const dds_topic_descriptor_t * d, const char * name,
                          const dds_listener_t * l) {
    return must(dds_create_reader(dp, must(dds_create_topic(dp, d, name, nullptr, nullptr), name),
                                  out_qos.get(), l),
                name);
  };
  const dds_entity_t w_cart = writer(&openral_msgs_msg_dds__CartesianDeltaChunk__desc,
                                     dds_name(topics::kCartesianDelta).c_str());
  const dds_entity_t w_grip = writer(&openral_msgs_msg_dds__GripperPositionChunk__desc,
                                     dds_name(topics::kGripperPosition).c_str());
  const dds_entity_t w_twist =
      writer(&openral_msgs_msg_dds__BodyTwistChunk__desc, dds_name(topics::kBodyTwist).c_str());
  // joint_states is what a latency-sensitive policy waits for: it is taken in Cyclone's receive
  // thread (listener, as ddsperf measures its RTT), saving the wake-up of an application thread.
  JsArrivals js;
  dds_listener_t * js_listener = dds_create_listener(&js);
  dds_lset_data_available(js_listener, take_joint_states);
  const dds_entity_t r_js = reader(&sensor_msgs_msg_dds__JointState__desc,
                                   dds_name(topics::kJointStates).c_str(), js_listener);
  dds_delete_listener(js_listener);
  const dds_entity_t r_st =
      reader(&openral_msgs_msg_dds__HalStatus__desc, dds_name(topics::kStatus).c_str(), nullptr);
  const dds_entity_t ws = must(dds_create_waitset(dp), "waitset");
  dds_waitset_attach(ws, dds_create_readcondition(r_st, DDS_ANY_STATE), 2);

  // Wait for the node: every writer matched and its status flowing.
  for (const dds_entity_t w : {w_cart, w_grip, w_twist}) {
    dds_publication_matched_status_t m{};
    for (int i = 0; i < 1500 && (dds_get_publication_matched_status(w, &m), m.current_count == 0);
         ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  std::map<std::uint64_t, std::uint64_t> first_tick;  // trace -> the tick applying it
  std::map<std::uint64_t, TickSeen> ticks;
  std::map<std::uint64_t, std::int64_t> sent_at;
  const auto take_all = [&] {
    void * buf[64] = {nullptr};
    dds_sample_info_t info[64];
    const dds_return_t n = dds_take(r_st, buf, info, 64, 64);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto * s = static_cast<openral_msgs_msg_dds__HalStatus_ *>(buf[i]);
      if (!info[i].valid_data) continue;
      ticks[s->tick] = TickSeen{s->sim_time_ns,
                                {s->tick_deadline_ns, s->tick_start_ns, s->input_queued_ns,
                                 s->step_start_ns, s->step_end_ns, s->record_queued_ns,
                                 s->joint_states_write_ns, s->joint_states_written_ns}};
      if (s->trace_id != 0) first_tick.emplace(s->trace_id, s->tick);
    }
    if (n > 0) dds_return_loan(r_st, buf, n);
  };

  openral_msgs_msg_dds__CartesianDeltaRow_ cart_row{{0.1, 0, 0, 0, 0, 0}};
  openral_msgs_msg_dds__BodyTwistRow_ twist_row{{0.05, 0, 0, 0, 0, 0}};
  double opening = 0.04;
  char frame[] = "base_link";
  char ee[] = "panda_hand";
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> phase(2.0, 3.0);
  const double period_ns = 1e9 / rate;
  // Trace ids above any earlier client's, so a node that already ran stays non-STALE.
  const std::uint64_t base = static_cast<std::uint64_t>(now_ns() / 1000);
  std::uint64_t seq = 0;  // each of the three writers writes once per trace: one count serves all
  const auto header = [&](std::uint64_t trace) {
    openral_msgs_msg_dds__ChunkHeader_ h{};
    h.trace_id = trace;
    h.seq = ++seq;
    h.chunk_count = static_cast<std::uint8_t>(chunks);
    const std::int64_t wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
    h.stamp.sec = static_cast<std::int32_t>(wall / 1000000000LL);
    h.stamp.nanosec = static_cast<std::uint32_t>(wall % 1000000000LL);
    h.frame_id = frame;
    h.ee_name = ee;
    return h;
  };
  std::uint64_t written = 0;
  const auto must_write = [&](dds_entity_t w, const void * sample) {
    dds_return_t rc;
    while ((rc = dds_write(w, sample)) == DDS_RETCODE_TIMEOUT) {
    }
    written += rc == DDS_RETCODE_OK;
  };
  const auto write_trace = [&](std::uint64_t trace) {
    const openral_msgs_msg_dds__ChunkHeader_ h = header(trace);
    openral_msgs_msg_dds__CartesianDeltaChunk_ c{h, {1, 1, &cart_row, false}};
    openral_msgs_msg_dds__GripperPositionChunk_ g{h, {1, 1, &opening, false}};
    openral_msgs_msg_dds__BodyTwistChunk_ b{h, {1, 1, &twist_row, false}};
    must_write(w_cart, &c);
    if (chunks == 3) {
      must_write(w_grip, &g);
      must_write(w_twist, &b);
    }
  };
  if (flood_s > 0.0) {
    const std::int64_t t0 = now_ns();
    const std::int64_t stop = t0 + static_cast<std::int64_t>(flood_s * 1e9);
    const double trace_period_ns = flood_rate > 0.0 ? 3e9 / flood_rate : 0.0;
    std::uint64_t k = 0;
    while (now_ns() < stop) {
      write_trace(base + ++k);
      if (trace_period_ns > 0.0) {
        const std::int64_t next =
            t0 + static_cast<std::int64_t>(static_cast<double>(k) * trace_period_ns);
        if (next - now_ns() > 200000)
          std::this_thread::sleep_for(std::chrono::nanoseconds(next - now_ns()));
      }
    }
    const double s = static_cast<double>(now_ns() - t0) * 1e-9;
    for (const dds_entity_t w : {w_cart, w_grip, w_twist}) (void)dds_wait_for_acks(w, DDS_SECS(30));
    std::printf("{\"written\": %llu, \"written_per_s\": %.1f}\n",
                static_cast<unsigned long long>(written), static_cast<double>(written) / s);
    dds_delete(dp);
    return 0;
  }
  take_all();
  const std::int64_t grid =
      ticks.empty() ? 0 : ticks.rbegin()->second.phases[0];  // a tick deadline
  if (phase_mode == "stratified" && grid == 0) {
    std::fprintf(
        stderr,
        "e2e_client: no tick deadline in the node's status (none yet, or a lockstep node): "
        "nothing to stratify on; use --phase random\n");
    return 1;
  }
  const std::int64_t period = std::llround(period_ns);  // as the node rounds it
  // When to write the trace after trace k: random, or two periods on and then forward to the grid
  // phase frac(k * golden ratio) * T.
  const auto next_send = [&](int k) -> std::int64_t {
    if (phase_mode == "random") {
      return now_ns() + static_cast<std::int64_t>(period_ns * phase(rng));
    }
    const double x = static_cast<double>(k) * 0.6180339887498949;
    const std::int64_t target = grid + static_cast<std::int64_t>((x - std::floor(x)) * period_ns);
    const std::int64_t earliest = now_ns() + 2 * period;
    return target + ((earliest - target) / period + 1) * period;
  };
  for (int k = 1; k <= traces; ++k) {
    const std::uint64_t trace = base + static_cast<std::uint64_t>(k);
    write_trace(trace);
    sent_at[trace] = now_ns();
    const std::int64_t next = next_send(k);
    while (now_ns() < next) {
      dds_waitset_wait(ws, nullptr, 0, next - now_ns());
      take_all();
    }
  }
  const std::int64_t end = now_ns() + 500000000;
  while (now_ns() < end) {
    dds_waitset_wait(ws, nullptr, 0, end - now_ns());
    take_all();
  }
  dds_set_listener(r_js, nullptr);
  const std::lock_guard<std::mutex> lock(js.mutex);
  const std::map<std::int64_t, std::int64_t> & js_arrival = js.by_stamp;
  // Per measured trace: sent, arrival, start of the tick before the applying one, its phases.
  std::vector<double> ms;
  std::string rows;
  for (const auto & [trace, sent] : sent_at) {
    const auto tick = first_tick.find(trace);
    if (tick == first_tick.end()) continue;
    const auto seen = ticks.find(tick->second);
    const auto before = ticks.find(tick->second - 1);
    if (seen == ticks.end() || before == ticks.end()) continue;
    const auto js = js_arrival.find(seen->second.stamp_ns);
    if (js == js_arrival.end()) continue;
    ms.push_back(static_cast<double>(js->second - sent) / 1e6);
    rows += (rows.empty() ? "[" : ", [") + std::to_string(sent) + ", " +
            std::to_string(js->second) + ", " + std::to_string(before->second.phases[1]);
    for (const std::int64_t p : seen->second.phases) rows += ", " + std::to_string(p);
    rows += "]";
  }
  std::sort(ms.begin(), ms.end());
  const auto q = [&](double p) {
    return ms.empty() ? -1.0 : ms[std::min(ms.size() - 1, static_cast<std::size_t>(p * ms.size()))];
  };
  std::printf(
      "{\"n\": %zu, \"sent\": %d, \"p50_ms\": %.4f, \"p99_ms\": %.4f, \"max_ms\": %.4f, \"rows\": "
      "[%s]}\n",
      ms.size(), traces, q(0.5), q(0.99), ms.empty() ? -1.0 : ms.back(), rows.c_str());
  dds_delete(dp);
  return ms.empty() ? 2 : 0;
}
