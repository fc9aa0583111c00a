// status.cpp: the fixed names of the engine's states and faults.
#include "engine/status.hpp"

namespace spmscan::engine {

const char* state_name(State s) {
  switch (s) {
    case State::kIdle:
      return "idle";
    case State::kCorrecting:
      return "correcting";
    case State::kApproach:
      return "approach";
    case State::kScanning:
      return "scanning";
    case State::kPaused:
      return "paused";
    case State::kMoving:
      return "moving";
    case State::kParking:
      return "parking";
    case State::kCalibrating:
      return "calibrating";
    case State::kFault:
      return "fault";
  }
  return "unknown";
}

const char* fault_text(Fault f) {
  switch (f) {
    case Fault::kNone:
      return "none";
    case Fault::kEmergencyStop:
      return "emergency stop";
    case Fault::kDriverError:
      return "driver error";
    case Fault::kDriverQueueFull:
      return "driver queue full";
    case Fault::kUnderrun:
      return "output underrun";
    case Fault::kLimit:
      return "drive beyond the voltage limits";
    case Fault::kHceRange:
      return "target outside the compensable range";
    case Fault::kDriverFault:
      return "driver fault event";
  }
  return "unknown";
}

}  // namespace spmscan::engine
