#ifndef OPENRAL_BINDINGS__POLICY_LINK_HPP_
#define OPENRAL_BINDINGS__POLICY_LINK_HPP_

/// @file
/// PolicyLink: a policy's whole connection to one node (docs/design.md §16), on the project's
/// Cyclone DDS and the node's idlc-generated C types. One participant (ROS_SECURITY_* as the
/// node reads them, enclave /policy by default, the node's namespace), the typed chunk writers
/// and the reset writer, and a reader for every output a policy uses: joint_states, ee_pose,
/// object_pose, status, drops and camera images. Samples are taken in data-available listeners
/// on Cyclone's receive thread and kept by tick stamp; callers wait for "the tick that applied
/// trace N" or "the episode reset request R started" on a condition variable.
///
/// Thread safety: every public member may be called from any thread at once; one mutex guards
/// the link's state (the listeners take it briefly to store a sample). Waits hold no lock
/// while they sleep. Nothing here runs on the node's tick: none of it is tick-safe.

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "slot_inverse.hpp"

namespace openral::bindings
{

struct LinkOptions
{
  int domain{0};
  std::string ns{"/"};               ///< the node's ROS 2 namespace
  std::string enclave{"/policy"};    ///< SROS2 enclave (ROS_SECURITY_ENCLAVE_OVERRIDE wins)
  std::filesystem::path robot_yaml;  ///< the robot description holding the layout
  std::string layout;                ///< "" = the description's default layout
  bool check_constants{true};        ///< a constant slot off its default is refused
  int command_depth{16};             ///< chunk writers' KEEP_LAST depth
  std::size_t keep{8};               ///< ticks kept per output, by stamp
  bool history{false};  ///< also keep every status and joint_states (a run's summary and digest)
};

/// The HalStatus fields a policy reads, copied out of one sample.
struct LinkStatus
{
  std::string backend;
  std::uint64_t tick{0};
  std::uint64_t physics_steps{0}, overruns{0}, missed_ticks{0};
  std::int64_t lateness_p50_ns{0}, lateness_p99_ns{0}, lateness_max_ns{0};
  std::int64_t work_p50_ns{0}, work_p99_ns{0}, work_max_ns{0};
  std::uint64_t cmd_vel_received{0}, cmd_vel_applied{0}, traces_taken{0}, rejected_actions{0};
  std::uint64_t diverged_steps{0}, active_source{0}, source_takeovers{0};
  bool cmd_vel_active{false};
  std::int64_t sim_time_ns{0};
  std::int64_t period_ns{0};
  std::uint64_t received{0}, applied{0}, pending{0};
  std::array<std::uint64_t, 24> dropped{};
  std::uint64_t partial_flushes{0};
  std::uint64_t publish_dropped{0};
  std::uint64_t last_applied_trace_id{0};
  std::uint64_t trace_id{0};
  std::uint64_t drop_events_lost{0};
  bool watchdog_tripped{false};
  std::array<double, 6> last_cartesian_delta{};
  std::uint64_t cmd_vel_dropped{0};  ///< sum over reasons
  std::uint64_t episode_id{0};
  std::uint64_t reset_request_id{0};
  std::uint8_t last_reset_result{0};
  std::uint64_t resets_refused{0};
  std::int64_t episode_start_ns{0};
  std::array<std::int64_t, 8> phases{};  ///< tick_deadline_ns .. joint_states_written_ns
  std::vector<std::string> camera_names;
  std::uint64_t frames_rendered{0};                   ///< sum over cameras
  std::uint64_t frames_skipped{0};                    ///< sum over cameras
  std::vector<std::uint64_t> camera_frames_rendered;  ///< per camera, camera_names' order
  std::vector<std::uint64_t> camera_frames_skipped;   ///< per camera, camera_names' order
  std::int64_t arrival_ns{0};                         ///< CLOCK_MONOTONIC when the link took it

  /// received == applied + pending + sum(dropped).
  bool conserved() const noexcept;
};

/// One camera frame, its pixels in the buffer Cyclone deserialized them into (no copy since).
struct Frame
{
  std::int64_t stamp_ns{0};
  std::uint32_t height{0}, width{0}, step{0};
  std::string encoding;
  std::uint8_t * data{nullptr};  ///< dds_alloc'ed; freed with dds_free by the destructor
  std::size_t size{0};
  Frame() = default;
  Frame(const Frame &) = delete;
  Frame & operator=(const Frame &) = delete;
  ~Frame();
};

/// What the node published for one tick: joints in the robot description's wire order.
struct TickState
{
  std::int64_t stamp_ns{0};
  std::array<double, 11> position{};
  std::array<double, 11> velocity{};
  std::array<double, 7> ee{};   ///< x y z qx qy qz qw, world frame
  std::array<double, 7> obj{};  ///< same, the object (has_object)
  bool has_object{false};
  std::vector<std::shared_ptr<const Frame>> images;  ///< in camera_names() order
  int stale_images{0};  ///< images that are an earlier tick's (a real-time node skipped one)
};

/// One joint_states as a run's history keeps it.
struct JointStatesRecord
{
  std::int64_t stamp_ns{0};
  std::int64_t arrival_ns{0};  ///< CLOCK_MONOTONIC when the link took it
  std::array<double, 11> position{};
  std::array<double, 11> velocity{};
};

/// One refused chunk, from openral/hal/drops.
struct LinkDrop
{
  std::uint64_t tick{0}, trace_id{0};
  std::uint8_t mode{0}, reason{0};
};

/// What a recording link saw and sent, serialized (CDR with its encapsulation header).
struct RecordedSample
{
  std::string key;           ///< joint_states, status, ee_pose, object_pose, drops, camera/<name>,
                             ///< cartesian_delta, gripper_position, body_twist
  std::int64_t stamp_ns{0};  ///< the sample's tick stamp (a chunk: the newest tick when sent)
  std::uint64_t tick{0};     ///< status: its tick
  std::vector<std::uint8_t> cdr;
};

enum class StatusCondition
{
  kAny,           ///< any status at all
  kAfterTick,     ///< tick > value
  kApplied,       ///< last_applied_trace_id >= value
  kReset,         ///< reset_request_id >= value
  kWatchdogHeld,  ///< watchdog_tripped
  kArrivedAfter,  ///< arrival_ns > value: a later sample, whatever its tick (a re-sent one too)
};

class PolicyLink
{
public:
  /// Build the participant, writers and readers. @throws ConfigError (security settings, the
  /// namespace, the description, the layout) or std::runtime_error naming the DDS call.
  explicit PolicyLink(const LinkOptions & options);
  ~PolicyLink();
  PolicyLink(const PolicyLink &) = delete;
  PolicyLink & operator=(const PolicyLink &) = delete;

  /// Delete the participant (and with it every writer, reader and listener). Idempotent. Not
  /// tick-safe (blocks on listeners in progress).
  void close();

  /// @return true once every chunk writer and the reset writer match a reader, within
  /// `timeout_s`. Not tick-safe (sleeps).
  [[nodiscard]] bool wait_matched(double timeout_s);

  /// Readers for `names`' camera/<name>/image_raw. Once; before that, no images. Not tick-safe.
  void open_cameras(const std::vector<std::string> & names);
  std::vector<std::string> camera_names() const;
  /// Frames taken per open camera since open_cameras (each stamp once), camera_names() order.
  /// Not tick-safe (takes the lock).
  std::vector<std::uint64_t> frames_received() const;

  /// Invert `rows` rows of the layout's size and write them as one trace `trace_id` (row k
  /// for the k-th tick). @return false with `error` set if a row cannot be inverted or a
  /// write failed (nothing written for a bad row). Not tick-safe (DDS writes, may block on
  /// reliable back-pressure).
  [[nodiscard]] bool send(const double * rows, std::size_t n_rows, std::uint64_t trace_id,
                          std::string & error);

  /// Write one ResetRequest; `initial` (base 3, arm 7, object 7) or nullptr for a seeded draw.
  /// Not tick-safe.
  [[nodiscard]] bool send_reset(std::uint64_t request_id, std::uint64_t seed,
                                const std::array<double, 17> * initial);

  /// The newest status meeting `condition` (against `value`), within `timeout_s`. Not
  /// tick-safe (blocks).
  [[nodiscard]] std::optional<LinkStatus> wait_status(StatusCondition condition,
                                                      std::uint64_t value, double timeout_s);

  /// The state of the tick at `stamp_ns` (joint_states, ee_pose, object_pose when the node
  /// publishes one, an image per open camera), within `timeout_s`. `exact_images` false: a
  /// camera without that tick's frame gets its newest earlier one after `image_grace_s`. Not
  /// tick-safe (blocks).
  [[nodiscard]] std::optional<TickState> wait_tick(std::int64_t stamp_ns, double timeout_s,
                                                   bool exact_images, double image_grace_s);

  /// The newest status (std::nullopt before the first). Not tick-safe (takes the lock).
  std::optional<LinkStatus> status() const;
  /// The node has an object: its object_pose writer is matched (a node makes it only for a
  /// scene with an object, and before its status writer, so this is known by the first status;
  /// a pose comes only from a matched writer). Not tick-safe.
  bool has_object() const;
  /// History (LinkOptions::history): every status and joint_states since the last call, in
  /// arrival order. Not tick-safe.
  std::pair<std::vector<LinkStatus>, std::vector<JointStatesRecord>> take_history();
  /// Drop events taken since the last call. Not tick-safe.
  std::vector<LinkDrop> take_drops();

  /// Recording: keep every output sample's CDR, and every chunk this link sends, until
  /// take_recorded(). Off by default (it costs a copy of each sample). Not tick-safe.
  void set_recording(bool on);
  bool recording() const;
  std::vector<RecordedSample> take_recorded();

  const SlotInverse & inverse() const noexcept { return inverse_; }
  /// DDS topics whose writer the enclave's permissions refused (empty unsecured).
  const std::vector<std::string> & refused() const noexcept { return refused_; }
  int domain() const noexcept { return options_.domain; }
  const std::string & ns() const noexcept { return ns_; }

  enum class Output
  {
    kJointStates,
    kEePose,
    kObjectPose,
    kStatus,
    kDrops,
    kImage,
    kChunk
  };
  /// A reader's listener argument: the link and what the reader is.
  struct ReaderSlot
  {
    PolicyLink * link{nullptr};
    Output output{Output::kStatus};
    std::size_t index{0};  ///< camera index, or chunk writer index for kChunk
    std::string key;       ///< RecordedSample::key
    /// Stored (release) once the fields are set, loaded (acquire) by the listener: the hand-off
    /// goes through Cyclone, whose synchronisation ThreadSanitizer cannot see.
    std::atomic<bool> ready{false};
  };
  /// Take everything `reader` holds (a listener's body, on Cyclone's receive thread). Not for
  /// callers; not tick-safe (allocates).
  void on_data(dds_entity_t reader, const ReaderSlot & slot);
  /// The object_pose reader matched a writer (a listener's body): the node has an object, known
  /// before its first status (it makes that writer first). Not for callers; not tick-safe.
  void on_object_writer_matched();

private:
  struct Pose7
  {
    std::array<double, 7> v{};
  };
  struct Joints
  {
    std::array<double, 11> position{};
    std::array<double, 11> velocity{};
  };
  /// A reader's listener argument, owned by slots_. Setup, not tick-safe.
  ReaderSlot * add_slot(Output output, std::size_t index, const std::string & key);
  dds_entity_t make_reader(const dds_topic_descriptor_t * type, const std::string & name,
                           ReaderSlot * slot, std::int32_t depth);
  template <class T>
  void keep(std::map<std::int64_t, T> & store, std::int64_t stamp, T value);
  bool tick_ready_locked(std::int64_t stamp) const;
  void record_locked(const std::string & key, std::int64_t stamp, std::uint64_t tick,
                     struct ddsi_serdata * sd);

  LinkOptions options_;
  std::string ns_;
  std::vector<std::string> joint_order_;  ///< the description's wire order
  SlotInverse inverse_;
  dds_entity_t owned_domain_{0};  ///< the domain this link made (0: the process had it already)
  dds_entity_t participant_{0};
  dds_entity_t w_cartesian_{0}, w_gripper_{0}, w_twist_{0}, w_reset_{0};  ///< 0: refused
  std::vector<std::string> refused_;
  std::array<std::uint64_t, 3> seq_{};  ///< per chunk writer: the last header.seq written
  std::mutex setup_mutex_;  ///< readers made after construction (cameras, recording), one at a time
  std::vector<std::unique_ptr<ReaderSlot>> slots_;

  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::atomic<int> tick_waiters_{0};  ///< threads in wait_tick (the state listeners wake only them)
  std::optional<LinkStatus> status_;
  std::map<std::int64_t, Joints> joints_;
  std::map<std::int64_t, Pose7> ee_;
  std::map<std::int64_t, Pose7> obj_;
  bool has_object_{false};
  std::vector<std::string> cameras_;
  std::vector<std::map<std::int64_t, std::shared_ptr<const Frame>>> frames_;
  std::vector<std::uint64_t> frames_received_;
  std::vector<LinkDrop> drops_;
  std::vector<LinkStatus> status_history_;
  std::vector<JointStatesRecord> js_history_;
  bool recording_{false};
  bool chunk_readers_{false};
  std::array<std::deque<std::int64_t>, 3>
      chunk_stamps_;  ///< per chunk reader: stamps of chunks sent, not yet read back
  std::vector<RecordedSample> recorded_;
  std::mutex write_mutex_;  ///< one trace's chunks written together, and seq_ with them
};

}  // namespace openral::bindings

#endif  // OPENRAL_BINDINGS__POLICY_LINK_HPP_
