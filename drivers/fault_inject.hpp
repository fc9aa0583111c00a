// fault_inject.hpp: the sim driver's injected fault event — at one write, a typed fault after
// which some outputs are unreachable (they hold their last value), for the engine's tests.
#pragma once

#include <cstdint>

#include "drivers/driver_fault.hpp"
#include "drivers/driver_options.hpp"

namespace spmscan {

/// "inject": {"fault_at_write": N, "fault_kind": "link_lost", "unreachable": ["x"]}.
struct FaultInjectOptions {
  std::uint64_t at_write = 0;  ///< 1-based write (counted from activate); 0 = never
  DriverFaultKind kind = DriverFaultKind::kLinkLost;
  ChannelMask reachable = kAllChannels;  ///< the outputs still driven after the event
};

/// Reads the "inject" object of options (absent: no fault); fault_at_write in [1, 2^53],
/// fault_kind one of driver_fault_names() but "none", unreachable a list of "x", "y", "z"
/// without repeats; the error names the field as driver.options.inject.<key>.
driver_options::Check read_fault_inject(const nlohmann::json& options, FaultInjectOptions* out);

}  // namespace spmscan
