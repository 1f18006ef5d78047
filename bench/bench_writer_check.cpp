// Per-sample cost of the per-writer record: what CommandReader does for every
// taken sample once its writer is known — one lookup in WriterRecords, the RIHS01 admit rule,
// and the header.seq gap check. Runs in the DDS command input (a listener on Cyclone's receive
// thread), never on the tick thread. The line goes to stdout, its JSON to stderr (json_line.hpp).
//   cmake --build build --target bench_writer_check && ./build/bench/bench_writer_check [writers]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "json_line.hpp"
#include "openral_hal/writer_records.hpp"

int main(int argc, char ** argv)
{
  using namespace openral::hal;
  const int writers = argc > 1 ? std::atoi(argv[1]) : 8;
  constexpr long kSamples = 20'000'000;
  WriterRecords table;
  // Realistic handles: 64-bit random-looking instance handles.
  std::vector<std::uint64_t> handles;
  for (int w = 0; w < writers; ++w) {
    handles.push_back(0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(w + 1));
    (void)table.find(handles.back(), [w] {
      WriterRecord r;
      r.verdict = w % 3 == 2 ? WriterVerdict::kWrongHash : WriterVerdict::kAccepted;
      r.source = static_cast<std::uint64_t>(w / 2 + 1);
      return std::optional<WriterRecord>(r);
    });
  }
  std::vector<double> per_sample_ns;
  long admitted_count = 0;
  std::uint64_t gaps = 0;
  for (int run = 0; run < 5; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < kSamples; ++i) {
      const std::uint64_t h = handles[static_cast<std::size_t>(i % writers)];
      WriterRecord * r = table.find(h, [] { return std::optional<WriterRecord>(); });
      if (r && admitted(r->verdict, false)) {
        ++admitted_count;
        // One sample in 128 skips a number: the gap path is measured too.
        gaps += r->next(r->last_seq + 1 + ((i & 127) == 0 ? 1 : 0)).missed;
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    per_sample_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kSamples);
  }
  std::sort(per_sample_ns.begin(), per_sample_ns.end());
  std::printf(
      "writer check: %d writers, %ld samples x 5 runs: median %.1f ns/sample (min %.1f, max %.1f); "
      "admitted %ld, gaps %llu\n",
      writers, kSamples, per_sample_ns[2], per_sample_ns[0], per_sample_ns[4], admitted_count,
      static_cast<unsigned long long>(gaps));
  openral::bench::JsonLine()
      .add("writers", writers)
      .add("samples", kSamples)
      .add("runs", 5)
      .add("median_ns_per_sample", per_sample_ns[2])
      .add("min_ns_per_sample", per_sample_ns[0])
      .add("max_ns_per_sample", per_sample_ns[4])
      .add("admitted", admitted_count)
      .add("gaps", static_cast<unsigned long long>(gaps))
      .print();
  std::printf(
      "reproduce: cmake --build build --target bench_writer_check && "
      "./build/bench/bench_writer_check %d\n",
      writers);
  return 0;
}
