// types.hpp: the values the engine's API side and its RT side hand each other — a move request,
// a command, an event — below both engine.hpp and renderer.hpp.
#pragma once

#include <cstdint>

#include "engine/play.hpp"
#include "engine/status.hpp"

namespace spmscan::engine {

/// Parameters of a vector move (move.to), sample coordinates.
struct MoveRequest {
  double x_nm = 0, y_nm = 0;  ///< target
  double speed_nm_s = 1000;   ///< tip speed
  double approach_rad = 0;    ///< direction of the final approach
  double approach_nm = 50;    ///< length of the final approach
  double settle_s = 0;        ///< hold after arrival for creep to settle
};

/// A request from the API thread to the RT thread (through the command ring).
struct Command {
  enum class Kind : std::uint8_t { kStart, kStop, kPause, kResume, kMove, kFaultReset, kPlay };
  Kind kind = Kind::kStop;  ///< what to do
  MoveRequest move{};       ///< kMove only
  /// kPlay only: the drive to play. The engine keeps its owner alive until the RT thread set a
  /// final outcome; the RT thread never frees it.
  PlayBuffer* play = nullptr;
};

/// One RT event for the API thread's log.
struct Event {
  enum class Kind : std::uint8_t { kStateChanged, kFaultLatched, kFrameDone, kOverrun } kind;
  State state;              ///< the state after the event
  Fault fault;              ///< the latched fault (kNone when none)
  std::uint64_t frame;      ///< frames completed since scan.start
  std::uint64_t heartbeat;  ///< RT period of the event
};

}  // namespace spmscan::engine
