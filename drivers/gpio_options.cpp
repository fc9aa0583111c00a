// gpio_options.cpp: the GPIO options of a bit-banged DAC, each line checked and used once.
#include "drivers/gpio_options.hpp"

#include <string>
#include <utility>
#include <vector>

namespace spmscan {
namespace {

using driver_options::Check;
using driver_options::kRoot;

const std::string kLines = std::string(kRoot) + ".lines";

// One wired signal: its field and offset.
struct Wire {
  std::string field;
  unsigned offset;
};

Check read_offset(const nlohmann::json& v, const std::string& field, unsigned* out) {
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0 ||
      v.get<std::int64_t>() > static_cast<std::int64_t>(kMaxGpioOffset))
    return ParamError{field,
                      v.dump(),
                      "a line offset, an integer in [0, " + std::to_string(kMaxGpioOffset) + "]",
                      {}};
  *out = v.get<unsigned>();
  return std::nullopt;
}

Check read_cs(const nlohmann::json& j, std::vector<Wire>* cs) {
  const std::string field = kLines + ".cs";
  if (!j.contains("cs"))
    return ParamError{field, "absent", "a line offset or a list of one per chip", "required"};
  const nlohmann::json& v = j["cs"];
  if (!v.is_array()) {
    unsigned off = 0;
    if (auto e = read_offset(v, field, &off)) return e;
    cs->push_back({field, off});
    return std::nullopt;
  }
  if (v.empty() || v.size() > kChannels)
    return ParamError{field, v.dump(), "a list of 1 … 3 line offsets (one per chip)", {}};
  for (std::size_t k = 0; k < v.size(); ++k) {
    unsigned off = 0;
    const std::string at = field + "[" + std::to_string(k) + "]";
    if (auto e = read_offset(v[k], at, &off)) return e;
    cs->push_back({at, off});
  }
  return std::nullopt;
}

// Appends signal `key` (when given, or required) as output index into *wires.
Check read_signal(const nlohmann::json& j, const char* key, bool required, std::vector<Wire>* wires,
                  int* index) {
  const std::string field = kLines + "." + key;
  if (!j.contains(key)) {
    if (required) return ParamError{field, "absent", "a line offset", "required"};
    return std::nullopt;
  }
  unsigned off = 0;
  if (auto e = read_offset(j[key], field, &off)) return e;
  *index = static_cast<int>(wires->size());
  wires->push_back({field, off});
  return std::nullopt;
}

Check check_distinct(const std::vector<Wire>& wires) {
  for (std::size_t i = 0; i < wires.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (wires[i].offset == wires[k].offset)
        return ParamError{wires[i].field, std::to_string(wires[i].offset),
                          "a line no other signal uses", "also " + wires[k].field};
  return std::nullopt;
}

Check read_backend(const nlohmann::json& o, GpioOptions* g) {
  std::string backend = "libgpiod";
  if (auto e = driver_options::read_string(o, "backend", kRoot, &backend)) return e;
  if (backend == "libgpiod")
    g->backend = GpioBackend::kLibgpiod;
  else if (backend == "recording")
    g->backend = GpioBackend::kRecording;
  else
    return ParamError{std::string(kRoot) + ".backend",
                      "\"" + backend + "\"",
                      "\"libgpiod\" or \"recording\"",
                      {}};
  if (auto e = driver_options::read_string(o, "chip", kRoot, &g->lines.chip)) return e;
  std::string active = "low";
  if (auto e = driver_options::read_string(o, "interlock_active", kRoot, &active)) return e;
  if (active != "low" && active != "high")
    return ParamError{
        std::string(kRoot) + ".interlock_active", "\"" + active + "\"", "\"low\" or \"high\"", {}};
  g->lines.interlock_active_low = active == "low";
  if (!o.contains("recording")) return std::nullopt;
  const std::string path = std::string(kRoot) + ".recording";
  if (g->backend != GpioBackend::kRecording)
    return ParamError{path, o["recording"].dump(), "absent", "only with backend \"recording\""};
  static constexpr const char* kKeys[] = {"interlock_at_sample"};
  if (auto e = driver_options::check_object(o["recording"], path, kKeys)) return e;
  return driver_options::read_uint(o["recording"], "interlock_at_sample", path, 1, 1ull << 53,
                                   &g->lines.trip_at_poll);
}

}  // namespace

driver_options::Check read_gpio_options(const nlohmann::json& options, SpiMode mode,
                                        GpioOptions* out) {
  static constexpr const char* kKeys[] = {"sclk",      "sdi",        "cs",          "ldac",
                                          "line_sync", "frame_sync", "pixel_clock", "interlock"};
  GpioOptions g;
  if (auto e = read_backend(options, &g)) return e;
  if (!options.contains("lines") || !options["lines"].is_object())
    return ParamError{kLines, options.contains("lines") ? options["lines"].dump() : "absent",
                      "an object with sclk, sdi and cs", "required"};
  const nlohmann::json& j = options["lines"];
  if (auto e = driver_options::check_object(j, kLines, kKeys)) return e;
  std::vector<Wire> wires;
  SpiWiring& w = g.wiring;
  if (auto e = read_signal(j, "sclk", true, &wires, &w.sclk)) return e;
  if (auto e = read_signal(j, "sdi", true, &wires, &w.sdi)) return e;
  std::vector<Wire> cs;
  if (auto e = read_cs(j, &cs)) return e;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    w.cs[k] = static_cast<int>(wires.size());
    wires.push_back(cs[k]);
  }
  g.chips = static_cast<int>(cs.size());
  const std::pair<const char*, int*> optional[] = {{"ldac", &w.ldac},
                                                   {"line_sync", &w.line_sync},
                                                   {"frame_sync", &w.frame_sync},
                                                   {"pixel_clock", &w.pixel_clock}};
  for (const auto& [key, index] : optional)
    if (auto e = read_signal(j, key, false, &wires, index)) return e;
  std::vector<Wire> all = wires;
  if (j.contains("interlock")) {
    unsigned off = 0;
    if (auto e = read_offset(j["interlock"], kLines + ".interlock", &off)) return e;
    all.push_back({kLines + ".interlock", off});
    g.lines.interlock = static_cast<int>(off);
  }
  if (auto e = check_distinct(all)) return e;
  for (std::size_t i = 0; i < wires.size(); ++i) {
    g.lines.offsets.push_back(wires[i].offset);
    g.lines.initial.push_back(spi_idle_level(w, mode, static_cast<int>(i)));
  }
  *out = std::move(g);
  return std::nullopt;
}

}  // namespace spmscan
