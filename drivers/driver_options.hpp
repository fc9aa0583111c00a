// driver_options.hpp: reading "driver.options" — typed fields with JSON paths, ranges and the
// output options every software driver shares.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/driver.hpp"
#include "model/result.hpp"

namespace spmscan::driver_options {

/// The path prefix of every driver option in errors.
inline constexpr const char* kRoot = "driver.options";

/// An error, or nothing when the field was read (or absent, keeping its default).
using Check = std::optional<ParamError>;

/// j must be an object (null counts as empty) whose keys are all in known; path names j.
Check check_object(const nlohmann::json& j, const std::string& path,
                   std::span<const char* const> known);
/// Reads the number j[key] in [lo, hi] into *out; absent keeps *out.
Check read_number(const nlohmann::json& j, const char* key, const std::string& path, double lo,
                  double hi, double* out);
/// Reads the integer j[key] in [lo, hi] into *out; absent keeps *out.
Check read_uint(const nlohmann::json& j, const char* key, const std::string& path, std::uint64_t lo,
                std::uint64_t hi, std::uint64_t* out);
/// Reads the array j[key] of at most max_size finite numbers into *out; absent keeps *out. An
/// element's error names it, e.g. "driver.options.piezo.play.thresholds_V[2]".
Check read_numbers(const nlohmann::json& j, const char* key, const std::string& path,
                   std::size_t max_size, std::vector<double>* out);
/// Reads the boolean j[key] into *out; absent keeps *out.
Check read_bool(const nlohmann::json& j, const char* key, const std::string& path, bool* out);
/// Reads the string j[key] into *out; absent keeps *out.
Check read_string(const nlohmann::json& j, const char* key, const std::string& path,
                  std::string* out);

/// The one rule for a driver's declared rate: refused when the engine's sample_rate_hz exceeds
/// rate_hz, naming driver.options.<key> with both numbers and `why`.
Check check_rate(const char* key, double rate_hz, double sample_rate_hz, const std::string& why);

/// The options the null, file and sim drivers share.
struct OutputOptions {
  std::array<ChannelInfo, kChannels> channels{};  ///< limits, park and LSB per channel
  double max_update_rate_hz = 1e6;                ///< declared highest sample rate
  std::uint32_t fifo_samples = 8192;              ///< depth of the emulated DAC FIFO
};

/// Reads "channels", "max_update_rate_hz" and "fifo_samples" from the options (object already
/// checked): X and Y ±300 V, Z ±10 V, park 0 V, resolution 20 bits over the range unless given;
/// max_update_rate_hz 1e6 (≥ sample_rate_hz); fifo_samples 8192 (16 … 4194304).
Check read_output(const nlohmann::json& options, double sample_rate_hz, OutputOptions* out);

/// Reads "queue_samples", the records an I/O queue holds: fifo_samples … 16777216 (a FIFO's
/// worth must fit), default max(65536, fifo_samples).
Check read_queue_samples(const nlohmann::json& options, std::uint32_t fifo_samples,
                         std::size_t* out);

/// Fault injection for tests ("inject": {...}, null driver): write number N (1-based, counted
/// from activate) fails with kDeviceError (the block not output, once), and write number M
/// sleeps stall_s seconds before it returns (the RT thread starved). 0 = never.
struct InjectOptions {
  std::uint64_t fail_write_at = 0;   ///< this write returns kDeviceError
  std::uint64_t stall_write_at = 0;  ///< this write sleeps stall_s first
  double stall_s = 0.0;              ///< (0, 60] s, required with stall_write_at
};

/// Reads the "inject" object (absent: no injection): fail_write_at and stall_write_at in
/// [1, 2^53], stall_s in (0, 60] s and given exactly when stall_write_at is.
Check read_inject(const nlohmann::json& options, InjectOptions* out);

/// Checks a file path option: not empty, not a directory, and its directory exists.
Check check_file_path(const std::string& field, const std::string& path);

/// The DriverInfo of a software driver with these options.
DriverInfo info(const std::string& name, const OutputOptions& o, bool has_true_position);

}  // namespace spmscan::driver_options
