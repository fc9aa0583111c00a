// config.cpp: fuzz target of the config loader — config::parse of any text, and an accepted
// config applied as a SIGHUP reload (api::reload) to a daemon on the null driver.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "fuzz_rig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spmscan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto parsed = config::parse(text, "fuzz");
  if (!parsed) {
    if (parsed.error().message().empty()) fuzz::harness_failure("a refusal without a message");
    return 0;
  }
  // The reload path: the fresh config's limits, profiles and defaults onto a running rig.
  fuzz::Rig rig(fuzz::scratch_dir() + "/config");
  config::DaemonConfig fresh = parsed.value();
  fresh.driver = rig.cfg.driver;
  fresh.state_dir = rig.cfg.state_dir;
  std::vector<std::string> notes;
  (void)api::reload(*rig.ctx, std::move(fresh), &notes);
  return 0;
}
