// calibrate_play_stub.cpp: TEMPORARY weak stand-ins for Engine::play_start and
// play_outcome_name until the engine's play (helper h6's daemon/engine/play.cpp, engine.cpp)
// is merged; its strong definitions replace these at link time. Delete this file then.
#include "engine/engine.hpp"
#include "engine/play.hpp"

namespace spmscan::engine {

[[gnu::weak]] const char* play_outcome_name(PlayOutcome o) {
  switch (o) {
    case PlayOutcome::kPending:
      return "pending";
    case PlayOutcome::kRunning:
      return "running";
    case PlayOutcome::kDone:
      return "done";
    case PlayOutcome::kStopped:
      return "stopped";
    case PlayOutcome::kFault:
      return "fault";
  }
  return "?";
}

[[gnu::weak]] Result<bool> Engine::play_start(std::shared_ptr<PlayBuffer>) {
  return ParamError{"play", "unavailable", "an engine that plays drives",
                    "Engine::play_start is not merged yet", ErrorKind::kBusy};
}

}  // namespace spmscan::engine
