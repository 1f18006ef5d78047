#ifndef OPENRAL_HAL__TESTS__DDS_POLICY_HPP_
#define OPENRAL_HAL__TESTS__DDS_POLICY_HPP_

// A policy-side Cyclone DDS participant for node tests, on a domain of the running test's own.

#include <dds/dds.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <thread>

#include "openral_hal/node/dds_qos.hpp"
#include "openral_msgs/msg/CartesianDeltaChunk.h"

namespace openral::hal::testing
{

/// Domain `id` reserved as openral_client.domains reserves one: an exclusive flock(2) on
/// DIR/<id>.lock (DIR: OPENRAL_DOMAIN_DIR, else /tmp/openral-domains), held by a descriptor left
/// open until the process exits. @return false if another live process holds it.
inline bool reserve_domain(std::uint32_t id)
{
  const char * dir_env = std::getenv("OPENRAL_DOMAIN_DIR");
  const std::string dir = dir_env != nullptr && *dir_env != '\0' ? dir_env : "/tmp/openral-domains";
  if (::mkdir(dir.c_str(), 01777) == 0) (void)::chmod(dir.c_str(), 01777);
  const std::string path = dir + "/" + std::to_string(id) + ".lock";
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);  // another user's file
  if (fd < 0) return false;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return false;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";  // for a human: who holds it
  if (::ftruncate(fd, 0) == 0) (void)!::write(fd, pid.data(), pid.size());
  return true;  // fd stays open: the lock lives as long as this process
}

/// A domain for the running test, of its own on this host: ctest runs the tests side by side,
/// each its own process, and a node that discovered another test's participants would count
/// their proxies as its own heap and take their chunks. Ids 201-230 first, then 1-200 (the
/// same locks keep them apart from openral_client's); the same test asking again gets its id.
inline std::uint32_t own_domain()
{
  static std::map<std::string, std::uint32_t> reserved;
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto found = reserved.find(name);
  if (found != reserved.end()) return found->second;
  for (std::uint32_t k = 0; k < 230; ++k) {
    const std::uint32_t id = k < 30 ? 201 + k : k - 29;
    if (reserve_domain(id)) return reserved[name] = id;
  }
  ADD_FAILURE() << "no DDS domain id free on this host (every /tmp/openral-domains lock is held)";
  return 0;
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
