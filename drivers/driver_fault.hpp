// driver_fault.hpp: a driver's typed fault events and the mask of the outputs it still reaches.
#pragma once

#include <cstdint>

namespace spmscan {

/// The analog output channels every driver serves, in this order.
enum class Channel : std::uint8_t { kX = 0, kY = 1, kZ = 2 };
inline constexpr int kChannels = 3;  ///< X, Y and the Z plane/tilt term

/// A set of output channels: bit c is channel c (Channel::kX = bit 0).
using ChannelMask = std::uint8_t;
inline constexpr ChannelMask kAllChannels = (1u << kChannels) - 1;  ///< X, Y and Z
/// The bit of one channel.
constexpr ChannelMask channel_bit(Channel c) {
  return static_cast<ChannelMask>(1u << static_cast<unsigned>(c));
}

/// What went wrong in the device (not in a call: those are DriverCode). Fixed texts via
/// driver_fault_text(), so the RT thread reports them without allocating.
enum class DriverFaultKind : std::uint8_t {
  kNone,             ///< no fault event
  kLinkLost,         ///< the link to (part of) the device is gone: its outputs hold or fall back
  kDeviceFault,      ///< the device reports an internal fault (a module's error register)
  kOverTemperature,  ///< an amplifier or module is over temperature
  kInterlock,        ///< an interlock input opened (door, enclosure, external stop)
  kPowerLoss,        ///< a supply of the device dropped out
};

/// Fixed text of a kind ("link lost", "interlock", …).
const char* driver_fault_text(DriverFaultKind k);
/// The kind's name in JSON ("link_lost", "interlock", …; "none").
const char* driver_fault_name(DriverFaultKind k);
/// The kind named `name` (as driver_fault_name gives it); false for an unknown name.
bool driver_fault_from_name(const char* name, DriverFaultKind* out);
/// The names, comma-separated, for error messages.
const char* driver_fault_names();

/// One fault event, polled by the engine's RT thread (Driver::poll_fault). The engine latches
/// its fault on the first one and parks the channels in `reachable`; the others it cannot drive.
struct DriverFault {
  DriverFaultKind kind = DriverFaultKind::kNone;
  ChannelMask reachable = kAllChannels;  ///< outputs the driver can still drive (to park)
  std::uint64_t sample = 0;  ///< engine sample index of the first block written after the event
};

}  // namespace spmscan
