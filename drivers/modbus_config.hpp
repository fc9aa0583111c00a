// modbus_config.hpp: the Modbus driver's options — transport, slave, register map per channel
// with volts ↔ counts scaling and word order, status registers, rate, timeouts and backoff.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "drivers/driver.hpp"
#include "drivers/driver_options.hpp"

namespace spmscan::modbus {

inline constexpr int kMinSlave = 1, kMaxSlave = 247;  ///< unicast slave ids (Modbus spec §4.1)
inline constexpr std::uint32_t kMaxAddress = 65535;   ///< the highest register address
/// The declared update rate unless given: what a set-point write of three channels sustains on
/// loopback against pymodbus here with margin (bench/bench_modbus: ≈ 4–6 k writes/s).
inline constexpr double kDefaultUpdateRateHz = 2000.0;
inline constexpr double kMaxUpdateRateHz = 100000.0;

enum class Transport : std::uint8_t { kTcp, kRtu };
enum class WordOrder : std::uint8_t { kBig, kLittle };  ///< big: the high word at the address
enum class Table : std::uint8_t { kHolding, kInput };   ///< function 3 or 4

/// One output channel's set-point register(s) and its volts ↔ counts scaling:
/// counts = min_count + (V − min_V)·(max_count − min_count)/(max_V − min_V), rounded.
struct ChannelMap {
  bool mapped = false;  ///< false: the channel is not written (the module has no such output)
  std::uint32_t address = 0;
  int words = 1;  ///< 1 (16-bit) or 2 (32-bit)
  WordOrder order = WordOrder::kBig;
  bool is_signed = false;
  double min_V = -10.0, max_V = 10.0;
  std::int64_t min_count = 0, max_count = 65535;
  double park_V = 0.0;  ///< the module's comms-watchdog safe value
};

/// The status register bits read back, each with the value that means a fault.
enum class StatusKind : std::uint8_t { kAmplifierEnable, kOverTemperature, kCommsWatchdog };
inline constexpr int kStatusKinds = 3;
struct StatusBit {
  bool used = false;
  Table table = Table::kInput;
  std::uint32_t address = 0;
  int bit = 0;
  int fault_when = 1;  ///< the bit's value that is a fault
};

/// Everything the driver's options say.
struct Config {
  Transport transport = Transport::kTcp;
  std::string host = "127.0.0.1";
  int port = 502;
  std::string device;
  int baud = 115200;
  char parity = 'N';
  int data_bits = 8, stop_bits = 1;
  int slave = 1;
  std::array<ChannelMap, kChannels> channels{};
  std::array<StatusBit, kStatusKinds> status{};
  double status_poll_hz = 10.0;
  double update_rate_hz = kDefaultUpdateRateHz;
  double response_timeout_s = 0.05;
  double reconnect_initial_s = 0.05, reconnect_max_s = 2.0;
  bool read_back = true;  ///< read the set-point registers at activate and on reconnect
  std::uint32_t fifo_samples = 1024;
};

/// Reads the options (driver.options) at the engine's sample rate; the error names the field.
Result<Config> read_config(const nlohmann::json& options, double sample_rate_hz);

/// Counts for volts (clamped into the scaling's range), and volts for counts.
std::int64_t to_counts(const ChannelMap& m, double volts) noexcept;
double to_volts(const ChannelMap& m, std::int64_t counts) noexcept;
/// The register words of counts in the channel's width and word order (words[0] at address).
void to_words(const ChannelMap& m, std::int64_t counts, std::uint16_t* words) noexcept;
std::int64_t from_words(const ChannelMap& m, const std::uint16_t* words) noexcept;

/// The DriverInfo of a configured Modbus driver.
DriverInfo info(const Config& c);

}  // namespace spmscan::modbus
