// Per-sample cost of the RIHS01 writer check (issue 8): what WriterGate::admit does for every
// taken sample once its writer is judged — one lookup in the per-writer verdict cache and the
// admit rule. Runs on the DDS input thread, never on the tick thread.
//   cmake --build build --target bench_writer_check && ./build/bench/bench_writer_check [writers]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "openral_hal/type_identity.hpp"

int main(int argc, char ** argv)
{
  using namespace openral::hal;
  const int writers = argc > 1 ? std::atoi(argv[1]) : 8;
  constexpr long kSamples = 20'000'000;
  WriterVerdicts cache;
  // Realistic handles: 64-bit random-looking instance handles.
  std::vector<std::uint64_t> handles;
  for (int w = 0; w < writers; ++w) {
    handles.push_back(0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(w + 1));
    (void)cache.verdict(handles.back(), [w] { return std::optional<WriterVerdict>(w % 3 == 2 ? WriterVerdict::kWrongHash : WriterVerdict::kAccepted); });
  }
  std::vector<double> per_sample_ns;
  long admitted_count = 0;
  for (int run = 0; run < 5; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < kSamples; ++i) {
      const std::uint64_t h = handles[static_cast<std::size_t>(i % writers)];
      const auto v = cache.verdict(h, [] { return std::optional<WriterVerdict>(); });
      admitted_count += (v && admitted(*v, false)) ? 1 : 0;
    }
    const auto t1 = std::chrono::steady_clock::now();
    per_sample_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kSamples);
  }
  std::sort(per_sample_ns.begin(), per_sample_ns.end());
  std::printf("writer check: %d writers, %ld samples x 5 runs: median %.1f ns/sample (min %.1f, max %.1f); admitted %ld\n",
              writers, kSamples, per_sample_ns[2], per_sample_ns[0], per_sample_ns[4], admitted_count);
  std::printf("reproduce: cmake --build build --target bench_writer_check && ./build/bench/bench_writer_check %d\n", writers);
  return 0;
}
