// CommandReader on real Cyclone DDS participants (loopback config, a domain of this process's
// own): chunks reach the tick's input queue through the data-available listener, a chunk that
// was already in the reader when the listeners went in is taken too, and stop() ends delivery.

#include "openral_hal/node/command_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <variant>

#include "hal_fixtures.hpp"
#include "openral_hal/node/dds_qos.hpp"
#include "openral_msgs/msg/CartesianDeltaChunk.h"

namespace openral::hal
{
namespace
{

/// A domain for the running test: ctest starts each test as its own process, all children of
/// one ctest, so the parent's pid plus the test's name gives the tests of one run distinct domains.
std::uint32_t own_domain()
{
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::size_t h = static_cast<std::size_t>(getppid()) % 29 + std::hash<std::string>{}(name) % 29;
  return 201 + static_cast<std::uint32_t>(h % 29);  // the three names here hash to 0, 23, 4 mod 29
}

/// A policy-side participant with one CARTESIAN_DELTA writer that announces our type hash.
class Policy
{
public:
  explicit Policy(std::uint32_t domain)
  {
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    const dds_entity_t topic = dds_create_topic(
      participant_, &openral_msgs_msg_dds__CartesianDeltaChunk__desc, "rt/openral/safe_action/cartesian_delta", nullptr,
      nullptr);
    const QosPtr qos = with_type_hash(make_qos(16).get(), &openral_msgs_msg_dds__CartesianDeltaChunk__desc);
    writer_ = dds_create_writer(participant_, topic, qos.get(), nullptr);
  }
  ~Policy() { dds_delete(participant_); }
  Policy(const Policy &) = delete;
  Policy & operator=(const Policy &) = delete;

  [[nodiscard]] bool matched(std::chrono::seconds timeout = std::chrono::seconds(10)) const
  {
    const auto end = std::chrono::steady_clock::now() + timeout;
    dds_publication_matched_status_t m{};
    while (std::chrono::steady_clock::now() < end) {
      if (dds_get_publication_matched_status(writer_, &m) == 0 && m.current_count > 0) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  void send(std::uint64_t trace)
  {
    openral_msgs_msg_dds__CartesianDeltaRow_ row{{0.1, 0, 0, 0, 0, 0}};
    char frame[] = "base_link";
    char ee[] = "panda_hand";
    openral_msgs_msg_dds__CartesianDeltaChunk_ c{};
    c.header.trace_id = trace;
    c.header.seq = trace;
    c.header.chunk_count = 1;
    c.header.frame_id = frame;
    c.header.ee_name = ee;
    c.rows = {1, 1, &row, false};
    ASSERT_EQ(dds_write(writer_, &c), DDS_RETCODE_OK);
  }

private:
  dds_entity_t participant_{0};
  dds_entity_t writer_{0};
};

/// The trace id of the next chunk in the input queue, waiting up to `timeout`; 0 if none came.
std::uint64_t next_trace(Channels & channels, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000))
{
  const auto end = std::chrono::steady_clock::now() + timeout;
  auto event = std::make_unique<InputEvent>();
  while (std::chrono::steady_clock::now() < end) {
    if (channels.input.try_pop(*event)) {
      const auto * chunk = std::get_if<SourcedChunk>(event.get());
      EXPECT_NE(chunk, nullptr) << "a refusal where a valid chunk was sent";
      return chunk ? chunk_header(chunk->chunk).trace_id : 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return 0;
}

/// The node's side: its DDS graph on a domain of this test's own, and the tick's channels.
class CommandReaderTest : public ::testing::Test
{
protected:
  std::uint32_t domain() const { return domain_; }
  std::unique_ptr<CommandReader> start_reader()
  {
    return std::make_unique<CommandReader>(graph_, description_, *channels_, false);
  }

  const std::uint32_t domain_ = own_domain();
  const RobotDescription description_ = testing::shipped_description();
  DdsGraph graph_{domain_, 256};
  std::unique_ptr<Channels> channels_ = std::make_unique<Channels>();
};

TEST_F(CommandReaderTest, a_chunk_reaches_the_input_queue_through_the_listener)
{
  const auto reader = start_reader();
  Policy policy(domain());
  ASSERT_TRUE(policy.matched());
  for (std::uint64_t trace = 1; trace <= 3; ++trace) {
    policy.send(trace);
    EXPECT_EQ(next_trace(*channels_), trace);
  }
}

TEST_F(CommandReaderTest, a_chunk_already_in_the_reader_when_the_listeners_go_in_is_taken)
{
  Policy policy(domain());
  ASSERT_TRUE(policy.matched());
  policy.send(7);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // delivered into the reader's history
  const auto reader = start_reader();
  EXPECT_EQ(next_trace(*channels_), 7u);
}

TEST_F(CommandReaderTest, after_stop_nothing_more_is_queued)
{
  const auto reader = start_reader();
  Policy policy(domain());
  ASSERT_TRUE(policy.matched());
  policy.send(1);
  ASSERT_EQ(next_trace(*channels_), 1u);
  reader->stop();
  reader->stop();  // idempotent
  policy.send(2);
  EXPECT_EQ(next_trace(*channels_, std::chrono::milliseconds(300)), 0u);
}

}  // namespace
}  // namespace openral::hal
