/// @file
/// link_threads: openral_hal's PolicyLink (bindings/policy_link.cpp) driven from several threads
/// at once against a running lockstep node, for ThreadSanitizer (scripts/tsan_link.sh builds it
/// with -fsanitize=thread and runs it; it is not part of the CMake build). One thread steps the
/// robot (send, wait for the applying tick's status, wait for that tick's state); the others read
/// the newest status, take drops and history, toggle recording and take the recorded samples,
/// while Cyclone's receive thread runs the link's listeners.
///
/// Usage: link_threads --domain N --robot-yaml PATH [--steps K]   (CYCLONEDDS_URI must be set)
/// Exit 0 when every step's tick came back; 1 otherwise.

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "policy_link.hpp"

int main(int argc, char ** argv)
{
  int domain = -1;
  int steps = 200;
  std::string yaml;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--domain") domain = std::atoi(argv[i + 1]);
    if (a == "--robot-yaml") yaml = argv[i + 1];
    if (a == "--steps") steps = std::atoi(argv[i + 1]);
  }
  if (domain < 0 || yaml.empty()) {
    std::fprintf(stderr, "usage: link_threads --domain N --robot-yaml PATH [--steps K]\n");
    return 1;
  }
  openral::bindings::LinkOptions o;
  o.domain = domain;
  o.robot_yaml = yaml;
  o.layout = "robosuite_panda_omron";
  o.check_constants = false;
  o.history = true;
  openral::bindings::PolicyLink link(o);
  if (!link.wait_matched(10.0)) {
    std::fprintf(stderr, "link_threads: no node matched\n");
    return 1;
  }
  const auto first = link.wait_status(openral::bindings::StatusCondition::kAny, 0, 10.0);
  if (!first) return 1;
  link.open_cameras(first->camera_names);
  std::atomic<bool> done{false};
  std::atomic<int> applied{0};
  std::thread stepper([&] {
    const std::array<double, 12> action{0, 0, 0.2, 0, 0, 0, 0, 0.1, 0, 0, 1, -1};
    std::uint64_t trace = first->last_applied_trace_id;
    for (int k = 0; k < steps; ++k) {
      std::string error;
      if (!link.send(action.data(), 1, ++trace, error)) break;
      const auto s = link.wait_status(openral::bindings::StatusCondition::kApplied, trace, 10.0);
      if (!s || !link.wait_tick(s->sim_time_ns, 10.0, true, 0.05)) break;
      applied.fetch_add(1);
    }
    done = true;
  });
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r) {
    readers.emplace_back([&, r] {
      int n = 0;
      while (!done) {
        (void)link.status();
        (void)link.has_object();
        (void)link.take_drops();
        (void)link.take_history();
        if (r == 1) {
          link.set_recording((++n / 16) % 2 == 0);
          (void)link.take_recorded();
        }
        (void)link.wait_status(openral::bindings::StatusCondition::kAfterTick, ~0ULL, 0.001);
      }
    });
  }
  stepper.join();
  for (std::thread & t : readers) t.join();
  link.close();
  std::printf("{\"steps\": %d, \"applied\": %d}\n", steps, applied.load());
  return applied.load() == steps ? 0 : 1;
}
