#ifndef OPENRAL_HAL__NODE__RESET_READER_HPP_
#define OPENRAL_HAL__NODE__RESET_READER_HPP_

/// @file
/// The episode reset input (docs/episodes.md): a data-available listener on the reset topic, run
/// by Cyclone's receive thread. Each request is checked and its initial state drawn or taken
/// (EpisodeRules) here, off the tick, and handed to the tick as one fixed-size ResetOrder; the
/// tick performs it between ticks or refuses it, and HalStatus acknowledges either way. Not
/// real-time: it logs every request.

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <mutex>

#include "openral_hal/episode.hpp"
#include "openral_hal/node/channels.hpp"
#include "openral_hal/node/dds_graph.hpp"

namespace openral::hal
{

class ResetReader
{
public:
  /// Setup: the listener on `graph.reset`, then a take of whatever arrived before it.
  /// @throws std::runtime_error. Not tick-safe.
  ResetReader(const DdsGraph & graph, const RobotDescription & description, Channels & channels);
  ~ResetReader();
  ResetReader(const ResetReader &) = delete;
  ResetReader & operator=(const ResetReader &) = delete;

  /// Remove the listener, waiting out a call in progress. Thread-safe; idempotent.
  void stop() noexcept;

private:
  /// Cyclone's data-available callback: take() under mutex_. Not tick-safe (locks, logs).
  static void on_data_available(dds_entity_t reader, void * arg);
  /// Take every request the reader holds and queue its order (a full queue: counted in
  /// Channels::resets_lost). Caller holds mutex_. Not tick-safe (logs every request).
  void take();

  const DdsGraph & graph_;
  EpisodeRules rules_;
  Channels & channels_;
  /// Cyclone may run a listener on more than one receive thread: one producer at a time into
  /// the reset queue. Never taken by the tick.
  std::mutex mutex_;
  /// Published with release, read with acquire in the listener (see CommandReader::ListenerArg).
  std::atomic<ResetReader *> self_{nullptr};
  std::atomic<std::uint64_t> listener_calls_{0};
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__RESET_READER_HPP_
