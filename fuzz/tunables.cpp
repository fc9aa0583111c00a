// tunables.cpp: fuzz target of the tunables loader — any bytes as <state_dir>/tunables.json
// (on tmpfs), read by Persistence::load and applied over the config's defaults by
// api::initial_settings, as the daemon does at start; the daemon must then start (app.cpp).
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_rig.hpp"

namespace {

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) spmscan::fuzz::harness_failure("cannot write " + path);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) spmscan::fuzz::harness_failure("cannot write " + path);
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

// The sections api::initial_settings reads from the tunables.
constexpr const char* kSections[] = {"profile", "model", "hce_enabled", "frame",
                                     "mode",    "drift", "limits"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spmscan;
  static const config::DaemonConfig cfg = fuzz::rig_config(fuzz::scratch_dir() + "/tunables");
  std::error_code ec;
  std::filesystem::remove_all(cfg.state_dir, ec);
  std::filesystem::create_directories(cfg.state_dir, ec);
  api::Persistence persistence(cfg.state_dir);
  write_file(persistence.path(), data, size);
  std::vector<std::string> warnings;
  const engine::Settings initial = api::initial_settings(cfg, persistence, &warnings);
  // Nothing of the file was kept (unreadable, or no section the settings read): the settings
  // are the config's defaults, from which an engine is made once per process (the first such
  // input); only a file with a section the settings read makes one each time.
  static bool defaults_checked = false;
  const nlohmann::json& kept = persistence.tunables();
  bool any = false;
  for (const char* section : kSections)
    any = any || (kept.is_object() && kept.contains(section));
  if (!any) {
    if (defaults_checked) return 0;
    defaults_checked = true;
  }
  // Whatever the file held, the daemon must start: with the tunables, or (as app.cpp does
  // when the engine refuses them) from the config's defaults.
  auto driver = make_driver(cfg.driver);
  auto info = driver->configure(cfg.driver_options, cfg.setup.sample_rate_hz);
  if (!info) fuzz::harness_failure("null driver refused: " + info.error().message());
  auto e = engine::Engine::make(cfg.setup, *driver, info.value(), initial, cfg.hard_limits);
  if (!e) e = engine::Engine::make(cfg.setup, *driver, info.value(), cfg.defaults, cfg.hard_limits);
  if (!e) fuzz::harness_failure("the defaults refused by the engine: " + e.error().message());
  e.value()->shutdown();
  return 0;
}
