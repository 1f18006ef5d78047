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

#include "dds_policy.hpp"
#include "hal_fixtures.hpp"

namespace openral::hal
{
namespace
{

/// The trace id of the next chunk in the input queue, waiting up to `timeout`; 0 if none came.
std::uint64_t next_trace(Channels & channels,
                         std::chrono::milliseconds timeout = std::chrono::milliseconds(5000))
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

  const std::uint32_t domain_ = testing::own_domain();
  const RobotDescription description_ = testing::shipped_description();
  DdsGraph graph_{domain_, 256};
  std::unique_ptr<Channels> channels_ = std::make_unique<Channels>();
};

TEST_F(CommandReaderTest, a_chunk_reaches_the_input_queue_through_the_listener)
{
  const auto reader = start_reader();
  testing::Policy policy(domain());
  ASSERT_TRUE(policy.matched());
  for (std::uint64_t trace = 1; trace <= 3; ++trace) {
    policy.send(trace);
    EXPECT_EQ(next_trace(*channels_), trace);
  }
}

TEST_F(CommandReaderTest, a_chunk_already_in_the_reader_when_the_listeners_go_in_is_taken)
{
  testing::Policy policy(domain());
  ASSERT_TRUE(policy.matched());
  policy.send(7);
  std::this_thread::sleep_for(
      std::chrono::milliseconds(200));  // delivered into the reader's history
  const auto reader = start_reader();
  EXPECT_EQ(next_trace(*channels_), 7u);
}

TEST_F(CommandReaderTest, after_stop_nothing_more_is_queued)
{
  const auto reader = start_reader();
  testing::Policy policy(domain());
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
