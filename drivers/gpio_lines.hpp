// gpio_lines.hpp: the GPIO line interface a bit-banged serial DAC drives — set an output line,
// read the interlock — with a libgpiod v1 back end and a recording one (every transition timed).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spmscan {

/// What the lines are: the chip, the output line offsets (index i of set() is offsets[i]) with
/// their levels at open, and the interlock input.
struct GpioLineConfig {
  std::string chip = "gpiochip0";    ///< libgpiod: a name, path, label or number
  std::vector<unsigned> offsets;     ///< output lines, in the order set() indexes them
  std::vector<bool> initial;         ///< their levels at open (same length)
  int interlock = -1;                ///< the interlock input's offset, −1 for none
  bool interlock_active_low = true;  ///< tripped when the line is (or falls) low
  std::uint64_t trip_at_poll = 0;    ///< recording only: the Nth interlock poll trips (0 never)
};

/// Output lines and an interlock input. Called from one thread (the driver's I/O thread);
/// set() and interlock_tripped() do not allocate in the libgpiod back end.
class GpioLines {
 public:
  virtual ~GpioLines() = default;
  /// Requests the lines; false with the reason in *error.
  virtual bool open(std::string* error) = 0;
  /// Drives output i (an index into GpioLineConfig::offsets) to level.
  virtual void set(int i, bool level) noexcept = 0;
  /// True when the interlock is at its active level or an active edge came since the last
  /// call (latched by the caller); false without an interlock.
  virtual bool interlock_tripped() noexcept = 0;
  /// Releases the lines (their outputs keep their last levels, as the kernel leaves them).
  virtual void close() noexcept = 0;
};

/// One recorded output transition.
struct LineTransition {
  std::int64_t t_ns = 0;  ///< CLOCK_MONOTONIC
  int line = 0;           ///< output index
  bool level = false;     ///< the new level
};

/// Records every transition of every output with its time (a set() to the level a line already
/// has is no transition and is not recorded); the interlock trips at poll trip_at_poll.
class RecordingLines final : public GpioLines {
 public:
  explicit RecordingLines(GpioLineConfig config, std::size_t reserve = 1u << 20);
  bool open(std::string* error) override;
  void set(int i, bool level) noexcept override;
  bool interlock_tripped() noexcept override;
  void close() noexcept override {}

  /// The transitions since open() (read after the I/O thread stopped).
  const std::vector<LineTransition>& transitions() const { return transitions_; }
  /// The level of output i now, and at open.
  bool level(int i) const { return levels_[i]; }
  bool initial(int i) const { return config_.initial[i]; }
  void clear() { transitions_.clear(); }  ///< forgets the transitions so far (benches)
  /// Transitions not recorded because kMaxTransitions were (the levels still follow).
  std::uint64_t dropped() const { return dropped_; }
  /// The most transitions kept (64 MB, ≈ 22000 AD5686 samples): memory stays bounded in a
  /// daemon run on the recording back end.
  static constexpr std::size_t kMaxTransitions = std::size_t{1} << 22;

 private:
  GpioLineConfig config_;
  std::vector<bool> levels_;
  std::vector<LineTransition> transitions_;
  std::uint64_t polls_ = 0;
  std::uint64_t dropped_ = 0;
};

/// The libgpiod v1 (Debian 12: 1.6.3) back end: the chip by gpiod_chip_open_lookup, the
/// outputs requested together (gpiod_line_request_bulk_output), each set by
/// gpiod_line_set_value; the interlock requested for its active edge's events, polled with a
/// zero timeout (gpiod_line_event_wait) and its level read.
std::unique_ptr<GpioLines> make_libgpiod_lines(GpioLineConfig config);

/// Opens the chip and checks that every offset exists, then closes it (configure's check);
/// false with the chip's name or the line in *error.
bool probe_gpio_chip(const GpioLineConfig& config, std::string* error);

}  // namespace spmscan
