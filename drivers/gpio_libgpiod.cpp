// gpio_libgpiod.cpp: the libgpiod v1 GPIO back end (outputs by bulk request, the interlock by
// edge events polled without waiting).
#include <gpiod.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "drivers/gpio_lines.hpp"

namespace spmscan {
namespace {

constexpr const char* kConsumer = "spmscand";

// The GPIO chips this machine has, for the error message.
std::string chips_present() {
  std::string names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("gpiochip", 0) == 0) names += (names.empty() ? "" : ", ") + n;
  }
  return names.empty() ? "none (/dev has no gpiochip*)" : names;
}

gpiod_chip* open_chip(const GpioLineConfig& c, std::string* error) {
  gpiod_chip* chip = gpiod_chip_open_lookup(c.chip.c_str());
  if (chip == nullptr)
    *error = "no GPIO chip \"" + c.chip + "\" (gpiod_chip_open_lookup: " + std::strerror(errno) +
             "); chips here: " + chips_present();
  return chip;
}

bool check_offsets(gpiod_chip* chip, const GpioLineConfig& c, std::string* error) {
  const unsigned n = gpiod_chip_num_lines(chip);
  auto bad = [&](unsigned off) {
    *error = "GPIO chip \"" + c.chip + "\" has lines 0 … " + std::to_string(n - 1) + ": no line " +
             std::to_string(off);
    return false;
  };
  for (unsigned off : c.offsets)
    if (off >= n) return bad(off);
  if (c.interlock >= 0 && static_cast<unsigned>(c.interlock) >= n)
    return bad(static_cast<unsigned>(c.interlock));
  return true;
}

class LibgpiodLines final : public GpioLines {
 public:
  explicit LibgpiodLines(GpioLineConfig c) : config_(std::move(c)) {}
  ~LibgpiodLines() override { close(); }

  bool open(std::string* error) override {
    close();
    chip_ = open_chip(config_, error);
    if (chip_ == nullptr || !check_offsets(chip_, config_, error)) return fail();
    gpiod_line_bulk_init(&bulk_);
    std::vector<unsigned> offsets = config_.offsets;
    std::vector<int> initial(config_.initial.begin(), config_.initial.end());
    if (gpiod_chip_get_lines(chip_, offsets.data(), offsets.size(), &bulk_) != 0 ||
        gpiod_line_request_bulk_output(&bulk_, kConsumer, initial.data()) != 0) {
      *error = "GPIO chip \"" + config_.chip +
               "\": requesting the output lines failed: " + std::strerror(errno);
      return fail();
    }
    requested_ = true;
    lines_.assign(bulk_.lines, bulk_.lines + bulk_.num_lines);
    if (config_.interlock >= 0) {
      interlock_ = gpiod_chip_get_line(chip_, static_cast<unsigned>(config_.interlock));
      const int r = interlock_ == nullptr ? -1
                    : config_.interlock_active_low
                        ? gpiod_line_request_falling_edge_events(interlock_, kConsumer)
                        : gpiod_line_request_rising_edge_events(interlock_, kConsumer);
      if (r != 0) {
        *error = "GPIO chip \"" + config_.chip + "\": requesting interlock line " +
                 std::to_string(config_.interlock) + " failed: " + std::strerror(errno);
        interlock_ = nullptr;
        return fail();
      }
    }
    return true;
  }

  void set(int i, bool level) noexcept override { gpiod_line_set_value(lines_[i], level); }

  bool interlock_tripped() noexcept override {
    if (interlock_ == nullptr) return false;
    const timespec zero{0, 0};
    bool tripped = false;
    while (gpiod_line_event_wait(interlock_, &zero) == 1) {  // drain the edges seen
      gpiod_line_event ev{};
      if (gpiod_line_event_read(interlock_, &ev) != 0) break;
      tripped = true;
    }
    const int v = gpiod_line_get_value(interlock_);
    return tripped || v < 0 || (v == 0) == config_.interlock_active_low;  // an error trips too
  }

  void close() noexcept override {
    if (interlock_ != nullptr) gpiod_line_release(interlock_);
    interlock_ = nullptr;
    if (requested_) gpiod_line_release_bulk(&bulk_);
    requested_ = false;
    lines_.clear();
    if (chip_ != nullptr) gpiod_chip_close(chip_);
    chip_ = nullptr;
  }

 private:
  bool fail() {
    close();
    return false;
  }

  GpioLineConfig config_;
  gpiod_chip* chip_ = nullptr;
  gpiod_line_bulk bulk_{};
  bool requested_ = false;
  std::vector<gpiod_line*> lines_;
  gpiod_line* interlock_ = nullptr;
};

}  // namespace

std::unique_ptr<GpioLines> make_libgpiod_lines(GpioLineConfig config) {
  return std::make_unique<LibgpiodLines>(std::move(config));
}

bool probe_gpio_chip(const GpioLineConfig& config, std::string* error) {
  gpiod_chip* chip = open_chip(config, error);
  if (chip == nullptr) return false;
  const bool ok = check_offsets(chip, config, error);
  gpiod_chip_close(chip);
  return ok;
}

}  // namespace spmscan
