#ifndef OPENRAL_HAL__TESTS__DDS_POLICY_HPP_
#define OPENRAL_HAL__TESTS__DDS_POLICY_HPP_

// A policy-side Cyclone DDS participant for node tests, on a domain of the running test's own.

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "openral_hal/node/dds_qos.hpp"
#include "openral_msgs/msg/CartesianDeltaChunk.h"

namespace openral::hal::testing
{

/// A domain for the running test: ctest starts each test as its own process, all children of
/// one ctest, so the parent's pid plus the test's name gives the tests of one run distinct domains.
inline std::uint32_t own_domain()
{
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::size_t h =
      static_cast<std::size_t>(getppid()) % 29 + std::hash<std::string>{}(name) % 29;
  return 201 + static_cast<std::uint32_t>(h % 29);
}

/// A policy-side participant with one CARTESIAN_DELTA writer that announces our type hash.
class Policy
{
public:
  explicit Policy(std::uint32_t domain)
  {
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    const dds_entity_t topic =
        dds_create_topic(participant_, &openral_msgs_msg_dds__CartesianDeltaChunk__desc,
                         "rt/openral/safe_action/cartesian_delta", nullptr, nullptr);
    const QosPtr qos =
        with_type_hash(make_qos(16).get(), &openral_msgs_msg_dds__CartesianDeltaChunk__desc);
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
    const auto now = std::chrono::system_clock::now().time_since_epoch();  // passes the stamp check
    c.header.stamp.sec =
        static_cast<std::int32_t>(std::chrono::duration_cast<std::chrono::seconds>(now).count());
    c.header.stamp.nanosec = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() % 1000000000);
    c.header.frame_id = frame;
    c.header.ee_name = ee;
    c.rows = {1, 1, &row, false};
    ASSERT_EQ(dds_write(writer_, &c), DDS_RETCODE_OK);
  }

private:
  dds_entity_t participant_{0};
  dds_entity_t writer_{0};
};

}  // namespace openral::hal::testing

#endif  // OPENRAL_HAL__TESTS__DDS_POLICY_HPP_
