// The node's live heap does not grow with traffic. The real panda_mobile_hal runs as a child
// process under tests/cpp/tools/live_heap.c (LD_PRELOAD: bytes and blocks in malloc right now, in
// a shared file), in lockstep so that many ticks take seconds, while this process is its policy
// on a participant of its own: a three-chunk trace per tick, each sent once the previous tick's
// status is in, and (with cameras) a subscriber of one camera's images. After a warm-up the live
// heap is read at every tick; its minimum over a window at the start and at the end of the run
// (a buffer in flight is no growth) may differ by a bound that one leaked block per trace
// exceeds several times over, in blocks and in bytes.

#include <dds/dds.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "address_sanitizer.hpp"
#include "dds_policy.hpp"
#include "live_heap.h"
#include "openral_hal/node/dds_qos.hpp"
#include "openral_hal/ros_names.hpp"
#include "openral_msgs/msg/BodyTwistChunk.h"
#include "openral_msgs/msg/CartesianDeltaChunk.h"
#include "openral_msgs/msg/GripperPositionChunk.h"
#include "openral_msgs/msg/HalStatus.h"
#include "openral_msgs/topics.hpp"
#include "sensor_msgs/msg/Image.h"

extern char ** environ;  // NOLINT: posix_spawn's environment

namespace openral::hal
{
namespace
{

/// What the node's live heap did between the end of the warm-up and the end of the run.
struct Growth
{
  std::int64_t bytes{0};
  std::int64_t small_bytes{0};  ///< in blocks under LIVE_HEAP_SMALL
  std::int64_t blocks{0};
  std::uint64_t traces{0};  ///< traces sent after the warm-up
  std::uint64_t images{0};  ///< camera images the policy took
};

/// The node executable under the live-heap counter, stopped (SIGTERM) and reaped on destruction.
class CountedNode
{
public:
  CountedNode(std::uint32_t domain, const std::vector<std::string> & args)
      : dir_(make_dir()), heap_path_(dir_ + "/live_heap"), log_path_(dir_ + "/node.log")
  {
    const int fd = open(heap_path_.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ftruncate(fd, sizeof(LiveHeap)) != 0) throw std::runtime_error("live_heap file");
    void * p = mmap(nullptr, sizeof(LiveHeap), PROT_READ, MAP_SHARED, fd, 0);
    close(fd);
    if (p == MAP_FAILED) throw std::runtime_error("cannot map the live_heap file");
    heap_ = static_cast<const LiveHeap *>(p);

    std::vector<std::string> env_strings{"LD_PRELOAD=" OPENRAL_LIVE_HEAP_SO,
                                         "OPENRAL_LIVE_HEAP_FILE=" + heap_path_};
    for (char ** e = environ; *e != nullptr; ++e) {
      if (std::string(*e).rfind("LD_PRELOAD=", 0) != 0) env_strings.emplace_back(*e);
    }
    std::vector<std::string> argv_strings{OPENRAL_NODE_EXE, "--domain", std::to_string(domain)};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char *> argv;
    std::vector<char *> envp;
    for (std::string & s : argv_strings) argv.push_back(s.data());
    for (std::string & s : env_strings) envp.push_back(s.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    posix_spawn_file_actions_addopen(&io, 1, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&io, 1, 2);
    const int rc = posix_spawn(&pid_, argv[0], &io, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&io);
    if (rc != 0) throw std::runtime_error("cannot start " OPENRAL_NODE_EXE);
  }
  ~CountedNode()
  {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    munmap(const_cast<LiveHeap *>(heap_), sizeof(LiveHeap));
    std::remove(heap_path_.c_str());
    std::remove(log_path_.c_str());
    rmdir(dir_.c_str());
  }
  CountedNode(const CountedNode &) = delete;
  CountedNode & operator=(const CountedNode &) = delete;

  pid_t pid() const { return pid_; }
  /// Whether the counter in the node's process writes to our file (the preload took).
  bool counted() const
  {
    return __atomic_load_n(&heap_->pid, __ATOMIC_ACQUIRE) == std::uint64_t(pid_);
  }
  std::int64_t bytes() const { return __atomic_load_n(&heap_->bytes, __ATOMIC_RELAXED); }
  std::int64_t small_bytes() const
  {
    return __atomic_load_n(&heap_->small_bytes, __ATOMIC_RELAXED);
  }
  std::int64_t blocks() const { return __atomic_load_n(&heap_->blocks, __ATOMIC_RELAXED); }
  std::uint64_t allocations() const
  {
    return __atomic_load_n(&heap_->allocations, __ATOMIC_RELAXED);
  }

  std::string log() const
  {
    std::ifstream in(log_path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

private:
  static std::string make_dir()
  {
    char tmpl[] = "/tmp/openral-live-heap-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp");
    return tmpl;
  }

  std::string dir_;
  std::string heap_path_;
  std::string log_path_;
  const LiveHeap * heap_{nullptr};
  pid_t pid_{-1};
};

/// A lockstep policy: a three-chunk trace, then the status of the tick that applied it.
class LockstepPolicy
{
public:
  LockstepPolicy(std::uint32_t domain, const char * camera)
  {
    dp_ = dds_create_participant(domain, nullptr, nullptr);
    const QosPtr cmd = make_qos(16);
    const auto writer = [&](const dds_topic_descriptor_t * d, const char * ros_name) {
      const std::string name = dds_topic_name("/", ros_name);
      const QosPtr q = with_type_hash(cmd.get(), d);
      return dds_create_writer(dp_, dds_create_topic(dp_, d, name.c_str(), nullptr, nullptr),
                               q.get(), nullptr);
    };
    const auto reader = [&](const dds_topic_descriptor_t * d, const std::string & ros_name,
                            std::int32_t depth) {
      const std::string name = dds_topic_name("/", ros_name);
      const QosPtr q = with_type_hash(make_qos(depth).get(), d);
      return dds_create_reader(dp_, dds_create_topic(dp_, d, name.c_str(), nullptr, nullptr),
                               q.get(), nullptr);
    };
    cart_ = writer(&openral_msgs_msg_dds__CartesianDeltaChunk__desc, topics::kCartesianDelta);
    grip_ = writer(&openral_msgs_msg_dds__GripperPositionChunk__desc, topics::kGripperPosition);
    twist_ = writer(&openral_msgs_msg_dds__BodyTwistChunk__desc, topics::kBodyTwist);
    status_ = reader(&openral_msgs_msg_dds__HalStatus__desc, topics::kStatus, 64);
    if (camera != nullptr) {
      image_ = reader(&sensor_msgs_msg_dds__Image__desc,
                      std::string("camera/") + camera + "/image_raw", 4);
    }
    waitset_ = dds_create_waitset(dp_);
    dds_waitset_attach(waitset_, dds_create_readcondition(status_, DDS_ANY_STATE), 0);
  }
  ~LockstepPolicy() { dds_delete(dp_); }
  LockstepPolicy(const LockstepPolicy &) = delete;
  LockstepPolicy & operator=(const LockstepPolicy &) = delete;

  /// Every writer matched the node and a status came (the lockstep node's tick-0 state).
  bool connect(std::chrono::seconds timeout)
  {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (const dds_entity_t w : {cart_, grip_, twist_}) {
      dds_publication_matched_status_t m{};
      while ((dds_get_publication_matched_status(w, &m), m.current_count == 0)) {
        if (std::chrono::steady_clock::now() > end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    while (!take_status()) {
      if (std::chrono::steady_clock::now() > end) return false;
      (void)dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(100));
    }
    return true;
  }

  /// Send trace `trace` and wait until a status says it was applied. @return false on timeout.
  bool step(std::uint64_t trace)
  {
    openral_msgs_msg_dds__ChunkHeader_ h{};
    h.trace_id = trace;
    h.seq = trace;
    h.chunk_count = 3;
    h.stamp.sec = static_cast<std::int32_t>(trace / 100);
    h.stamp.nanosec = static_cast<std::uint32_t>(trace % 100) * 10000000U;
    char frame[] = "base_link";
    char ee[] = "panda_hand";
    h.frame_id = frame;
    h.ee_name = ee;
    const double s = (trace % 200 < 100) ? 0.1 : -0.1;  // back and forth: the robot stays home
    openral_msgs_msg_dds__CartesianDeltaRow_ cart_row{{s, 0, 0, 0, 0, 0}};
    openral_msgs_msg_dds__BodyTwistRow_ twist_row{{0.5 * s, 0, 0, 0, 0, s}};
    double opening = 0.04 + 0.2 * s;
    openral_msgs_msg_dds__CartesianDeltaChunk_ c{h, {1, 1, &cart_row, false}};
    openral_msgs_msg_dds__GripperPositionChunk_ g{h, {1, 1, &opening, false}};
    openral_msgs_msg_dds__BodyTwistChunk_ b{h, {1, 1, &twist_row, false}};
    if (dds_write(cart_, &c) != DDS_RETCODE_OK || dds_write(grip_, &g) != DDS_RETCODE_OK ||
        dds_write(twist_, &b) != DDS_RETCODE_OK) {
      return false;
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (last_.last_applied_trace_id < trace) {
      if (std::chrono::steady_clock::now() > end) return false;
      (void)dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(100));
      take_status();
    }
    take_images();
    return true;
  }

  const openral_msgs_msg_dds__HalStatus_ & last() const { return last_; }
  std::uint64_t images() const { return images_; }

private:
  bool take_status()
  {
    void * buf[16] = {nullptr};
    dds_sample_info_t info[16];
    bool got = false;
    dds_return_t n = 0;
    while ((n = dds_take(status_, buf, info, 16, 16)) > 0) {
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        const auto * st = static_cast<const openral_msgs_msg_dds__HalStatus_ *>(buf[i]);
        // Only the fields read here: the sample's strings and sequences stay in the loan.
        last_.tick = st->tick;
        last_.last_applied_trace_id = st->last_applied_trace_id;
        last_.received = st->received;
        last_.applied = st->applied;
        last_.pending = st->pending;
        std::copy(std::begin(st->dropped), std::end(st->dropped), std::begin(last_.dropped));
        got = true;
      }
      dds_return_loan(status_, buf, n);
    }
    return got;
  }

  void take_images()
  {
    if (image_ == 0) return;
    void * buf[4] = {nullptr};
    dds_sample_info_t info[4];
    dds_return_t n = 0;
    while ((n = dds_take(image_, buf, info, 4, 4)) > 0) {
      for (dds_return_t i = 0; i < n; ++i) images_ += info[i].valid_data ? 1 : 0;
      dds_return_loan(image_, buf, n);
    }
  }

  dds_entity_t dp_{0};
  dds_entity_t cart_{0};
  dds_entity_t grip_{0};
  dds_entity_t twist_{0};
  dds_entity_t status_{0};
  dds_entity_t image_{0};
  dds_entity_t waitset_{0};
  openral_msgs_msg_dds__HalStatus_ last_{};
  std::uint64_t images_{0};
};

/// Run `ticks` lockstep ticks of a node started with `args`; the live heap's minimum over the
/// `window` ticks after `warmup` against its minimum over the last `window` ticks.
Growth live_heap_growth(const std::vector<std::string> & args, const char * camera, int ticks,
                        int warmup, int window)
{
  // OPENRAL_TEST_DOMAIN, as the Python tests read it, for a run beside other DDS traffic.
  const char * fixed = std::getenv("OPENRAL_TEST_DOMAIN");
  const std::uint32_t domain =
      fixed != nullptr ? static_cast<std::uint32_t>(std::atoi(fixed)) : testing::own_domain();
  CountedNode node(domain, args);
  LockstepPolicy policy(domain, camera);
  Growth g;
  if (!policy.connect(std::chrono::seconds(30))) {
    ADD_FAILURE() << "the node never came up; its log:\n" << node.log();
    return g;
  }
  EXPECT_TRUE(node.counted()) << "live_heap.so is not counting the node";
  Growth first{INT64_MAX, INT64_MAX, INT64_MAX};
  Growth last{INT64_MAX, INT64_MAX, INT64_MAX};
  const auto take_min = [&node](Growth & m) {
    m.bytes = std::min(m.bytes, node.bytes());
    m.small_bytes = std::min(m.small_bytes, node.small_bytes());
    m.blocks = std::min(m.blocks, node.blocks());
  };
  const std::uint64_t allocations_before = node.allocations();
  for (int t = 1; t <= ticks; ++t) {
    if (!policy.step(static_cast<std::uint64_t>(t))) {
      ADD_FAILURE() << "trace " << t << " was not applied in time; the node's log:\n" << node.log();
      return g;
    }
    if (t > warmup && t <= warmup + window) {
      take_min(first);
    } else if (t > ticks - window) {
      take_min(last);
    }
  }
  // The counter is live: the node allocates off the tick (DDS samples) all along.
  EXPECT_GT(node.allocations(), allocations_before + static_cast<std::uint64_t>(ticks));
  const openral_msgs_msg_dds__HalStatus_ & s = policy.last();
  const std::uint64_t dropped =
      std::accumulate(std::begin(s.dropped), std::end(s.dropped), std::uint64_t{0});
  EXPECT_EQ(s.received, s.applied + s.pending + dropped);
  EXPECT_EQ(s.applied, 3U * static_cast<std::uint64_t>(ticks));
  g.bytes = last.bytes - first.bytes;
  g.small_bytes = last.small_bytes - first.small_bytes;
  g.blocks = last.blocks - first.blocks;
  g.traces = static_cast<std::uint64_t>(ticks - warmup - window);
  g.images = policy.images();
  std::printf(
      "live heap over %llu traces after the warm-up: %+lld bytes (%+lld in small blocks), %+lld "
      "blocks\n",
      static_cast<unsigned long long>(g.traces), static_cast<long long>(g.bytes),
      static_cast<long long>(g.small_bytes), static_cast<long long>(g.blocks));
  return g;
}

class LiveHeap_ : public ::testing::Test
{
protected:
  void SetUp() override
  {
    if (OPENRAL_UNDER_ASAN) GTEST_SKIP() << "ASan owns malloc; live_heap.so cannot interpose it";
    // Never Cyclone's default configuration (multicast on the external interface); ctest sets it.
    ASSERT_NE(std::getenv("CYCLONEDDS_URI"), nullptr) << "set CYCLONEDDS_URI (loopback config)";
  }
};

// A block leaked per trace would be `traces` more blocks and at least 24 bytes each: both bounds
// are a small fraction of that. Large blocks in flight at the end of a window (an image's sample
// waiting for its reader's acknowledgement, a frame's GL buffers) are why all
// bytes get only a coarse bound, and why the fine one is on bytes in small blocks.
constexpr std::int64_t kMaxBlocks = 64;
constexpr std::int64_t kMaxSmallBytes = 16 * 1024;
constexpr std::int64_t kMaxBytes = 2 * 1024 * 1024;

TEST_F(LiveHeap_, twin_node_with_a_policy_does_not_grow_over_20000_ticks)
{
  const Growth g =
      live_heap_growth({"--backend", "twin", "--rate", "100", "--lockstep", "--cameras", "none"},
                       nullptr, 20000, 2000, 500);
  ASSERT_GT(g.traces, 15000U);
  EXPECT_LE(g.blocks, kMaxBlocks);
  EXPECT_LE(g.small_bytes, kMaxSmallBytes);
  EXPECT_LE(g.bytes, kMaxBytes);
  // A leak per trace breaks both fine bounds.
  EXPECT_LT(kMaxBlocks, static_cast<std::int64_t>(g.traces) / 100);
  EXPECT_LT(kMaxSmallBytes, 24 * static_cast<std::int64_t>(g.traces) / 10);
}

TEST_F(LiveHeap_, mujoco_node_with_cameras_and_a_subscriber_does_not_grow_over_5000_ticks)
{
  const Growth g = live_heap_growth({"--backend", "mujoco", "--rate", "100", "--lockstep",
                                     "--cameras", "robot0_eye_in_hand,robot0_agentview_left"},
                                    "robot0_eye_in_hand", 5000, 1000, 300);
  ASSERT_GT(g.traces, 3000U);
  EXPECT_GE(g.images, 5000U / 5 - 10);  // every 5th tick renders (20 Hz of 100 Hz)
  EXPECT_LE(g.blocks, kMaxBlocks);
  EXPECT_LE(g.small_bytes, kMaxSmallBytes);
  EXPECT_LE(g.bytes, kMaxBytes);
  EXPECT_LT(kMaxBlocks, static_cast<std::int64_t>(g.traces) / 40);
  EXPECT_LT(kMaxSmallBytes, 24 * static_cast<std::int64_t>(g.traces) / 4);
}

}  // namespace
}  // namespace openral::hal
