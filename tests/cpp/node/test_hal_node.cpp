// HalNode: the whole node in this process, on real Cyclone DDS (a domain of the test's own) and
// the twin backend. A policy's chunks go in, joint_states and status come out through the state
// publisher, and every received chunk is accounted for when it stops. Plus its lifecycle rules.

#include "openral_hal/node/hal_node.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds_policy.hpp"
#include "openral_hal/config_error.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/stop_slice.hpp"
#include "openral_msgs/msg/HalStatus.h"
#include "sensor_msgs/msg/JointState.h"

namespace openral::hal
{
namespace
{

constexpr double kRateHz = 100.0;
constexpr double kSeconds = 1.0;

NodeConfig twin_config(std::uint32_t domain)
{
  NodeOverrides o;
  o.backend = "twin";
  o.rate_hz = kRateHz;
  o.domain = domain;
  o.duration_s = kSeconds;
  NodeConfig c = NodeConfig::load(OPENRAL_SOURCE_DIR "/config/panda_mobile/node.yaml", o);
  c.fallback_cyclone_config = OPENRAL_SOURCE_DIR "/config/cyclonedds-loopback.xml";
  return c;
}

/// A RELIABLE, KEEP_ALL reader of one of the node's outputs, in a participant of its own.
class Listener
{
public:
  Listener(std::uint32_t domain, const dds_topic_descriptor_t * type, const char * topic_name)
  {
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    const dds_entity_t topic = dds_create_topic(participant_, type, topic_name, nullptr, nullptr);
    dds_qos_t * qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    reader_ = dds_create_reader(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
  }
  ~Listener() { dds_delete(participant_); }
  Listener(const Listener &) = delete;
  Listener & operator=(const Listener &) = delete;

  /// Takes everything waiting; calls `each(sample)` per valid sample and returns how many.
  template <typename Sample, typename Each>
  int take(Each && each)
  {
    int n = 0;
    void * samples[32] = {};
    dds_sample_info_t infos[32];
    for (int got; (got = dds_take(reader_, samples, infos, 32, 32)) > 0;) {
      for (int i = 0; i < got; ++i) {
        if (infos[i].valid_data) {
          each(*static_cast<const Sample *>(samples[i]));
          ++n;
        }
      }
      (void)dds_return_loan(reader_, samples, got);
    }
    return n;
  }

private:
  dds_entity_t participant_{0};
  dds_entity_t reader_{0};
};

TEST(HalNode, a_policys_chunks_are_applied_and_the_state_publisher_reports_every_tick)
{
  const std::uint32_t domain = testing::own_domain();
  HalNode node(twin_config(domain));
  node.configure();
  Listener joint_states(domain, &sensor_msgs_msg_dds__JointState__desc, "rt/joint_states");
  Listener status(domain, &openral_msgs_msg_dds__HalStatus__desc, "rt/openral/hal/status");
  testing::Policy policy(domain);
  ASSERT_TRUE(policy.matched());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the listeners' readers match too

  node.activate();
  EXPECT_EQ(node.state(), HalNode::State::kActive);
  std::uint64_t sent = 0;
  int names = 0;
  int js = 0;
  std::uint64_t last_status_tick = 0;
  while (!node.finished()) {
    policy.send(++sent);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    js += joint_states.take<sensor_msgs_msg_dds__JointState_>(
        [&](const sensor_msgs_msg_dds__JointState_ & m) {
          names = static_cast<int>(m.name._length);
        });
    status.take<openral_msgs_msg_dds__HalStatus_>(
        [&](const openral_msgs_msg_dds__HalStatus_ & s) { last_status_tick = s.tick; });
  }
  node.deactivate();  // the publisher drains what the tick left
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  js += joint_states.take<sensor_msgs_msg_dds__JointState_>([](const auto &) {});
  status.take<openral_msgs_msg_dds__HalStatus_>(
      [&](const openral_msgs_msg_dds__HalStatus_ & s) { last_status_tick = s.tick; });

  const TickRecord & last = node.last_record();
  const auto ticks = static_cast<std::uint64_t>(kRateHz * kSeconds);
  EXPECT_EQ(last.tick, ticks);
  EXPECT_EQ(last.snapshot.physics_steps, ticks);
  EXPECT_EQ(last_status_tick, ticks) << "the final status reached the listener";
  EXPECT_EQ(js, static_cast<int>(ticks)) << "one joint_states per tick";
  EXPECT_EQ(names, 11);
  EXPECT_GT(last.counters.applied, 0u);
  EXPECT_LE(last.counters.received, sent);
  EXPECT_TRUE(last.counters.conserved());
}

TEST(HalNode, its_steps_run_in_order_and_once)
{
  HalNode node(twin_config(testing::own_domain()));
  EXPECT_THROW(node.activate(), std::logic_error);
  EXPECT_THROW((void)node.last_record(), std::logic_error);
  node.configure();
  EXPECT_EQ(node.state(), HalNode::State::kInactive);
  EXPECT_THROW(node.configure(), std::logic_error);
  node.activate();
  EXPECT_THROW((void)node.last_record(), std::logic_error);
  node.deactivate();
  node.deactivate();  // idempotent
  EXPECT_EQ(node.state(), HalNode::State::kInactive);
  EXPECT_THROW(node.activate(), std::logic_error);
  node.shutdown();
  node.shutdown();
  EXPECT_EQ(node.state(), HalNode::State::kFinalized);
}

// A stop is rung through to every thread: it does not wait out their stop slices (a lockstep
// tick thread between traces, the publisher between records), which every env's close and
// every eval command would otherwise pay.
TEST(HalNode, an_idle_lockstep_node_stops_without_waiting_out_a_stop_slice)
{
  const std::uint32_t domain = testing::own_domain();
  NodeConfig c = twin_config(domain);
  c.lockstep = true;
  HalNode node(std::move(c));
  node.configure();
  Listener status(domain, &openral_msgs_msg_dds__HalStatus__desc, "rt/openral/hal/status");
  testing::Policy policy(domain);
  ASSERT_TRUE(policy.matched());
  node.activate();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::uint64_t applied = 0;
  policy.send(1);
  while (applied == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    status.take<openral_msgs_msg_dds__HalStatus_>(
        [&](const openral_msgs_msg_dds__HalStatus_ & s) { applied = s.applied; });
  }
  ASSERT_EQ(applied, 1U) << "the trace ticked the node";
  // Idle past a tick's slice: both threads are now in a wait of their own.
  std::this_thread::sleep_for(std::chrono::nanoseconds(kStopSliceNs) * 3 / 2);
  const auto t0 = std::chrono::steady_clock::now();
  node.deactivate();
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took, std::chrono::nanoseconds(kStopSliceNs) / 2)
      << std::chrono::duration_cast<std::chrono::milliseconds>(took).count() << " ms";
  EXPECT_TRUE(node.last_record().counters.conserved());
}

/// The names of this process' threads (their /proc comm).
std::vector<std::string> thread_names()
{
  std::vector<std::string> names;
  for (const auto & task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    std::getline(comm, name);
    names.push_back(name);
  }
  return names;
}

TEST(HalNode, names_its_tick_publisher_and_reader_threads_while_active)
{
  const auto has = [](const std::vector<std::string> & names, const char * name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  HalNode node(twin_config(testing::own_domain()));
  node.configure();
  EXPECT_FALSE(has(thread_names(), "hal_tick")) << "no tick thread before activate";
  node.activate();
  // Each thread names itself as it starts, which may be just after activate() returns.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  const auto all_named = [&](const std::vector<std::string> & names) {
    return has(names, "hal_tick") && has(names, "hal_publish") && has(names, "hal_status");
  };
  std::vector<std::string> names = thread_names();
  while (!all_named(names) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    names = thread_names();
  }
  node.deactivate();
  for (const char * name : {"hal_tick", "hal_publish", "hal_status"}) {
    EXPECT_TRUE(has(names, name)) << name;
  }
}

TEST(HalNode, without_cyclonedds_uri_the_fallback_config_is_its_domains_not_the_environments)
{
  const char * uri = std::getenv("CYCLONEDDS_URI");
  const std::string saved = uri != nullptr ? uri : "";
  unsetenv("CYCLONEDDS_URI");
  {
    HalNode node(twin_config(testing::own_domain()));
    node.configure();  // its domain on the loopback-only config
    EXPECT_EQ(node.state(), HalNode::State::kInactive);
    EXPECT_EQ(std::getenv("CYCLONEDDS_URI"),
              nullptr);  // other participants of the process unchanged
    node.shutdown();
  }
  NodeConfig c = twin_config(testing::own_domain());
  c.fallback_cyclone_config.clear();
  HalNode without_fallback(std::move(c));
  EXPECT_THROW(without_fallback.configure(), ConfigError);
  if (!saved.empty()) setenv("CYCLONEDDS_URI", saved.c_str(), 1);
}

TEST(HalNode, a_required_real_time_option_that_fails_stops_configure_before_dds)
{
  NodeConfig c = twin_config(testing::own_domain());
  c.realtime.require = true;
  c.realtime.cpu = 100000;
  HalNode node(std::move(c));
  EXPECT_THROW(node.configure(), RealtimeError);
  EXPECT_EQ(node.state(), HalNode::State::kUnconfigured);
}

}  // namespace
}  // namespace openral::hal
