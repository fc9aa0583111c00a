// modbus_link.hpp: one libmodbus connection (TCP or RTU) to the module — set-point writes,
// read-back and status reads, each failure typed as a link error or a Modbus exception.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "drivers/modbus_config.hpp"

struct _modbus;  // libmodbus' modbus_t, kept out of the includers

namespace spmscan::modbus {

/// Why a request failed: a Modbus exception reply (the link is fine) or a link error.
struct LinkError {
  int exception = 0;  ///< the exception code (1 … 11), 0 for a link error (timeout, reset, …)
  std::string text;   ///< "write of holding registers 0 … 5 to slave 1 at 127.0.0.1:502: …"
};

/// The fixed meaning of a Modbus exception code ("illegal data address"; Modbus application
/// protocol v1.1b3 §7), "unknown exception" for another.
const char* exception_meaning(int code);

/// A connection to one slave. Not thread-safe: the driver's I/O thread owns it while active.
class Link {
 public:
  explicit Link(const Config& c);
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  /// Opens the connection (TCP connect or the serial port) with the configured response
  /// timeout; false with the reason in *e.
  bool connect(LinkError* e);
  void close();                                       ///< closes; connect() may follow
  bool connected() const { return ctx_ != nullptr; }  ///< between connect() and close()
  std::string where() const;                          ///< "127.0.0.1:502, slave 1"

  /// Writes one sample's set-points: one write_registers when the mapped channels' registers
  /// are contiguous, else one per channel.
  bool write(const std::array<double, kChannels>& volts, LinkError* e);
  /// Reads the mapped channels' set-point registers back as volts (unmapped: park_V).
  bool read_setpoints(std::array<double, kChannels>* volts, LinkError* e);
  /// Reads the configured status bits (unused ones: their no-fault value).
  bool read_status(std::array<int, kStatusKinds>* bits, LinkError* e);

 private:
  bool fail(const char* what, std::uint32_t first, int count, LinkError* e) const;

  Config c_;
  _modbus* ctx_ = nullptr;
  bool contiguous_ = false;  // the mapped channels' registers form one run
  std::uint32_t first_ = 0;  // its first address
  int count_ = 0;            // and its length
};

}  // namespace spmscan::modbus
