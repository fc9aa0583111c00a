// last_run.cpp: the start-up reading of the previous run's output page (log and engine hook).
#include "service/last_run.hpp"

#include <spdlog/spdlog.h>

#include <ctime>
#include <string>

namespace spmscan::service {
namespace {

std::string utc_text(std::int64_t unix_ns) {
  const std::time_t t = static_cast<std::time_t>(unix_ns / 1000000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

void resume_from_last_run(engine::Engine& e) {
  const engine::OutputPage& page = e.output_page();
  if (!page.error().empty()) {
    spdlog::error("output page: {}; the outputs of this run are not persisted", page.error());
  }
  if (!page.had_previous()) return;
  if (!page.previous()) {
    spdlog::warn("output page {} refused, ignored: {}", page.path(),
                 page.previous().error().message);
    return;
  }
  const engine::PageRecord& r = page.previous().value();
  const auto& v = r.volts;
  const std::string what = fmt::format(
      "pid {} at {} ({}), fault {}: outputs x {} V, y {} V, z {} V, amplifier {}, {}", r.pid,
      utc_text(r.unix_ns), engine::state_name(r.state), engine::fault_text(r.fault), v[0], v[1],
      v[2], r.amplifier_enable ? "on" : "off", r.parked ? "parked" : "not parked");
  if (r.clean) {
    spdlog::info("last run stopped cleanly: {}", what);
  } else {
    spdlog::warn("last run did not stop cleanly (crash or kill): last record {}", what);
  }
  if (!engine::should_resume_outputs(r, engine::this_boot_id())) {
    if (!r.parked) spdlog::warn("last run was on another boot: its outputs are not assumed");
    return;
  }
  auto notes = e.set_initial_outputs(v, r.amplifier_enable);
  if (!notes) {
    spdlog::warn("output page: cannot start from its outputs: {}", notes.error().message());
    return;
  }
  for (const auto& n : notes.value())
    spdlog::warn("output page: {}", n);
  const auto& from = *e.initial_outputs();
  spdlog::warn("starting from the last outputs (x {} V, y {} V, z {} V), ramping to park", from[0],
               from[1], from[2]);
}

}  // namespace spmscan::service
