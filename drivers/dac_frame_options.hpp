// dac_frame_options.hpp: reading a serial DAC's frame options ("driver.options.dac") into a
// FrameConfig, each error naming the field, its value and the allowed range.
#pragma once

#include <nlohmann/json.hpp>

#include "drivers/dac_frame.hpp"
#include "drivers/driver_options.hpp"

namespace spmscan {

/// Reads options["dac"] (required): {"type": "ad5791" | "ad5686" | "dac8568", "bits" (one of
/// the family's resolutions, default the largest), "command" ("write_dac" for the AD5791,
/// "write_input" (default) or "write_update" for the others), "update" ("ldac" (default when
/// ldac_wired), "software", "each"), "cpol", "cpha" (0/1; the DAC's latching edge must be the
/// falling one: (1, 0) — the default — or (0, 1)), "prefix", "feature" (DAC8568 only, 0 … 15),
/// "address": {"x", "y", "z"} (the chip's channel 0 … n−1, distinct; not for the AD5791: one
/// chip per axis), "span_V": {"x": [lo, hi], …} (the volts at code 0 and full scale; default
/// the channel's min_V … max_V)}. The channel limits in `shared` must lie inside the span.
driver_options::Check read_dac_frame(const nlohmann::json& options,
                                     const driver_options::OutputOptions& shared, bool ldac_wired,
                                     FrameConfig* out);

}  // namespace spmscan
