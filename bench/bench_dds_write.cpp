// What one joint_states dds_write costs, and on what: the node's writer (JointState,
// 11 names, the node's QoS) written at a tick's pace, timed around dds_write alone, against a
// reader in a child process (or none). Loopback config via CYCLONEDDS_URI. The table goes to
// stdout, one JSON line a case to stderr (json_line.hpp).
//   cmake --build build --target bench_dds_write
//   CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml build/bench/bench_dds_write DOMAIN
//   [HZ] [N]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds.h"
#include "json_line.hpp"
#include "openral_hal/node/dds_qos.hpp"
#include "sensor_msgs/msg/JointState.h"

namespace
{

std::int64_t now_ns()
{
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

constexpr const char * kTopic = "bench/joint_states";

/// The child: one reader that takes every sample in Cyclone's receive thread, until killed.
[[noreturn]] void run_reader(dds_domainid_t domain)
{
  const dds_entity_t dp = dds_create_participant(domain, nullptr, nullptr);
  const openral::hal::QosPtr q = openral::hal::make_qos(256);
  dds_listener_t * l = dds_create_listener(nullptr);
  dds_lset_data_available(l, [](dds_entity_t r, void *) {
    void * buf[16] = {nullptr};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_take(r, buf, info, 16, 16);
    if (n > 0) dds_return_loan(r, buf, n);
  });
  (void)dds_create_reader(
      dp, dds_create_topic(dp, &sensor_msgs_msg_dds__JointState__desc, kTopic, nullptr, nullptr),
      q.get(), l);
  for (;;) pause();
}

/// Median / p99 [us] of `n` paced writes of `sample` on `w`.
std::pair<double, double> time_writes(dds_entity_t w, const void * sample, double hz, int n)
{
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(n));
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / hz));
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    next += period;
    std::this_thread::sleep_until(next);
    const std::int64_t t0 = now_ns();
    (void)dds_write(w, sample);
    us.push_back(static_cast<double>(now_ns() - t0) / 1e3);
  }
  std::sort(us.begin(), us.end());
  return {us[us.size() / 2], us[us.size() * 99 / 100]};
}

void json_case(const char * reader, double hz, int n, std::pair<double, double> p50_p99)
{
  openral::bench::JsonLine()
      .add("reader", reader)
      .add("hz", hz)
      .add("n", n)
      .add("write_p50_us", p50_p99.first)
      .add("write_p99_us", p50_p99.second)
      .print();
}

}  // namespace

int main(int argc, char ** argv)
{
  if (argc == 3 && std::string(argv[2]) == "reader")
    run_reader(static_cast<dds_domainid_t>(std::atoi(argv[1])));
  if (argc < 2 || std::getenv("CYCLONEDDS_URI") == nullptr) {
    std::fprintf(stderr, "usage: bench_dds_write DOMAIN [HZ=500] [N=2000] (CYCLONEDDS_URI set)\n");
    return 1;
  }
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const double hz = argc > 2 ? std::atof(argv[2]) : 500.0;
  const int n = argc > 3 ? std::atoi(argv[3]) : 2000;

  std::array<std::string, 11> names{};
  std::array<char *, 11> name_ptrs{};
  for (std::size_t i = 0; i < names.size(); ++i) {
    names[i] = i < 9 ? "panda_joint" + std::to_string(i + 1)
                     : "panda_finger_joint" + std::to_string(i - 8);
    name_ptrs[i] = names[i].data();
  }
  std::array<double, 11> x{};
  sensor_msgs_msg_dds__JointState_ js{};
  js.name = {11, 11, name_ptrs.data(), false};
  js.position = js.velocity = js.effort = {11, 11, x.data(), false};
  char frame[] = "";
  js.header.frame_id = frame;

  const dds_entity_t dp = dds_create_participant(domain, nullptr, nullptr);
  const openral::hal::QosPtr q = openral::hal::with_type_hash(
      openral::hal::make_qos(10).get(), &sensor_msgs_msg_dds__JointState__desc);
  const dds_entity_t w = dds_create_writer(
      dp, dds_create_topic(dp, &sensor_msgs_msg_dds__JointState__desc, kTopic, nullptr, nullptr),
      q.get(), nullptr);
  const auto [m0, p0] = time_writes(w, &js, hz, n);
  std::printf("no reader:                 dds_write p50 %6.1f us  p99 %7.1f us\n", m0, p0);
  json_case("none", hz, n, {m0, p0});

  const pid_t child = fork();
  if (child == 0) {
    // A fresh process image: Cyclone's threads do not survive fork.
    char reader[] = "reader";
    char * args[] = {argv[0], argv[1], reader, nullptr};
    execv(argv[0], args);
    _exit(127);
  }
  dds_publication_matched_status_t m{};
  while (dds_get_publication_matched_status(w, &m), m.current_count == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto [m1, p1] = time_writes(w, &js, hz, n);
  std::printf("reader in another process: dds_write p50 %6.1f us  p99 %7.1f us  (%.0f Hz, n=%d)\n",
              m1, p1, hz, n);
  json_case("another process", hz, n, {m1, p1});
  const auto [m2, p2] = time_writes(w, &js, 1e6, n);
  std::printf("same, back to back:        dds_write p50 %6.1f us  p99 %7.1f us\n", m2, p2);
  json_case("another process, back to back", 1e6, n, {m2, p2});
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
  dds_delete(dp);
  return 0;
}
