// driver_options.cpp: typed reads of driver options, each error naming its JSON path.
#include "drivers/driver_options.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "model/param_check.hpp"

namespace spmscan::driver_options {
namespace {

std::string join(const std::string& path, const char* key) {
  return path + "." + key;
}

ParamError bad_type(const std::string& field, const nlohmann::json& v, const char* allowed) {
  return {field, v.dump(), allowed, {}};
}

std::string range(double lo, double hi) {
  return "a number in [" + check::num(lo) + ", " + check::num(hi) + "]";
}

constexpr double kVoltLimit = 1e4;      // no amplifier input or output is larger
constexpr double kResolutionBits = 20;  // default LSB: a 20-bit DAC over the range
constexpr std::uint64_t kFifoMin = 16, kFifoMax = 1u << 22;
constexpr double kRateMax = 1e8;

Check read_channel(const nlohmann::json& j, const std::string& path, ChannelInfo* c) {
  static constexpr const char* kKeys[] = {"min_V", "max_V", "park_V", "resolution_V"};
  if (auto e = check_object(j, path, kKeys)) return e;
  if (auto e = read_number(j, "min_V", path, -kVoltLimit, kVoltLimit, &c->min_V)) return e;
  if (auto e = read_number(j, "max_V", path, -kVoltLimit, kVoltLimit, &c->max_V)) return e;
  if (!(c->max_V > c->min_V))
    return check::bad(join(path, "max_V"), c->max_V, "> min_V (" + check::num(c->min_V) + ")");
  c->park_V = std::clamp(c->park_V, c->min_V, c->max_V);
  if (auto e = read_number(j, "park_V", path, c->min_V, c->max_V, &c->park_V)) return e;
  const double span = c->max_V - c->min_V;
  c->resolution_V = span / std::exp2(kResolutionBits);
  return read_number(j, "resolution_V", path, 0.0, span, &c->resolution_V);
}

}  // namespace

Check check_object(const nlohmann::json& j, const std::string& path,
                   std::span<const char* const> known) {
  if (j.is_null()) return std::nullopt;
  if (!j.is_object()) return bad_type(path, j, "an object");
  for (const auto& [key, value] : j.items()) {
    bool found = false;
    std::string names;
    for (const char* k : known) {
      found = found || key == k;
      names += (names.empty() ? "" : ", ") + std::string(k);
    }
    if (!found)
      return ParamError{path + "." + key, value.dump(), "one of the keys " + names,
                        "unknown option"};
  }
  return std::nullopt;
}

Check read_number(const nlohmann::json& j, const char* key, const std::string& path, double lo,
                  double hi, double* out) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j.at(key);
  const std::string field = join(path, key);
  if (!v.is_number()) return bad_type(field, v, range(lo, hi).c_str());
  const double x = v.get<double>();
  if (!check::within(x, lo, hi)) return check::bad(field, x, range(lo, hi));
  *out = x;
  return std::nullopt;
}

Check read_uint(const nlohmann::json& j, const char* key, const std::string& path, std::uint64_t lo,
                std::uint64_t hi, std::uint64_t* out) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j.at(key);
  const std::string field = join(path, key);
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number()) return ParamError{field, v.dump(), allowed, {}};
  const double x = v.get<double>();
  if (!(x >= static_cast<double>(lo) && x <= static_cast<double>(hi)) || x != std::floor(x))
    return ParamError{field, v.dump(), allowed, {}};
  *out = static_cast<std::uint64_t>(x);
  return std::nullopt;
}

Check read_numbers(const nlohmann::json& j, const char* key, const std::string& path,
                   std::size_t max_size, std::vector<double>* out) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j.at(key);
  const std::string field = join(path, key);
  const std::string allowed = "an array of at most " + std::to_string(max_size) + " numbers";
  if (!v.is_array() || v.size() > max_size) return bad_type(field, v, allowed.c_str());
  std::vector<double> xs;
  xs.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) return bad_type(field + "[" + std::to_string(i) + "]", v[i], "a number");
    xs.push_back(v[i].get<double>());
  }
  *out = std::move(xs);
  return std::nullopt;
}

Check read_bool(const nlohmann::json& j, const char* key, const std::string& path, bool* out) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j.at(key);
  if (!v.is_boolean()) return bad_type(join(path, key), v, "true or false");
  *out = v.get<bool>();
  return std::nullopt;
}

Check read_string(const nlohmann::json& j, const char* key, const std::string& path,
                  std::string* out) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j.at(key);
  if (!v.is_string()) return bad_type(join(path, key), v, "a string");
  *out = v.get<std::string>();
  return std::nullopt;
}

Check check_rate(const char* key, double rate_hz, double sample_rate_hz, const std::string& why) {
  if (!(sample_rate_hz > rate_hz)) return std::nullopt;
  return check::bad(join(kRoot, key), rate_hz,
                    "≥ the sample rate " + check::num(sample_rate_hz) + " Hz", why);
}

Check read_output(const nlohmann::json& options, double sample_rate_hz, OutputOptions* out) {
  if (!(sample_rate_hz > 0.0 && sample_rate_hz <= kRateMax))
    return check::bad("sample_rate_hz", sample_rate_hz, range(0, kRateMax), "the engine's rate");
  OutputOptions o;
  o.channels[0] = {-300.0, 300.0, 0.0, 0.0};
  o.channels[1] = o.channels[0];
  o.channels[2] = {-10.0, 10.0, 0.0, 0.0};
  const std::string channels_path = join(kRoot, "channels");
  const nlohmann::json none;
  const nlohmann::json& channels =
      options.is_object() && options.contains("channels") ? options.at("channels") : none;
  static constexpr const char* names[kChannels] = {"x", "y", "z"};
  if (auto e = check_object(channels, channels_path, names)) return e;
  for (int c = 0; c < kChannels; ++c) {
    const nlohmann::json& ch =
        channels.is_object() && channels.contains(names[c]) ? channels.at(names[c]) : none;
    if (auto e = read_channel(ch, join(channels_path, names[c]), &o.channels[c])) return e;
  }
  if (auto e =
          read_number(options, "max_update_rate_hz", kRoot, 1.0, kRateMax, &o.max_update_rate_hz))
    return e;
  if (auto e = check_rate("max_update_rate_hz", o.max_update_rate_hz, sample_rate_hz,
                          "the driver cannot output the engine's rate"))
    return e;
  std::uint64_t fifo = o.fifo_samples;
  if (auto e = read_uint(options, "fifo_samples", kRoot, kFifoMin, kFifoMax, &fifo)) return e;
  o.fifo_samples = static_cast<std::uint32_t>(fifo);
  *out = o;
  return std::nullopt;
}

Check read_queue_samples(const nlohmann::json& options, std::uint32_t fifo_samples,
                         std::size_t* out) {
  constexpr std::uint64_t kQueueDefault = 1u << 16, kQueueMax = 1u << 24;
  std::uint64_t n = std::max<std::uint64_t>(kQueueDefault, fifo_samples);
  if (auto e = read_uint(options, "queue_samples", kRoot, fifo_samples, kQueueMax, &n)) {
    e->reason = "the I/O queue must hold a FIFO's worth (fifo_samples)";
    return e;
  }
  *out = static_cast<std::size_t>(n);
  return std::nullopt;
}

Check read_inject(const nlohmann::json& options, InjectOptions* out) {
  static constexpr const char* kKeys[] = {"fail_write_at", "stall_write_at", "stall_s"};
  if (!options.is_object() || !options.contains("inject")) return std::nullopt;
  const nlohmann::json& j = options["inject"];
  const std::string path = join(kRoot, "inject");
  if (auto e = check_object(j, path, kKeys)) return e;
  if (j.is_null()) return std::nullopt;
  constexpr std::uint64_t kMaxWrite = 1ull << 53;
  InjectOptions o;
  if (auto e = read_uint(j, "fail_write_at", path, 1, kMaxWrite, &o.fail_write_at)) return e;
  if (auto e = read_uint(j, "stall_write_at", path, 1, kMaxWrite, &o.stall_write_at)) return e;
  if (auto e = read_number(j, "stall_s", path, 1e-6, 60.0, &o.stall_s)) return e;
  if ((o.stall_write_at != 0) != j.contains("stall_s")) {
    return ParamError{path + (o.stall_write_at != 0 ? ".stall_s" : ".stall_write_at"),
                      "absent",
                      "stall_write_at and stall_s given together",
                      {}};
  }
  *out = o;
  return std::nullopt;
}

Check check_file_path(const std::string& field, const std::string& path) {
  const std::string allowed = "a file path in an existing directory";
  if (path.empty()) return ParamError{field, "\"\"", allowed, {}};
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) return ParamError{field, path, allowed, "it is a directory"};
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    return ParamError{field, path, allowed, "no directory " + dir.string()};
  return std::nullopt;
}

DriverInfo info(const std::string& name, const OutputOptions& o, bool has_true_position) {
  DriverInfo d;
  d.name = name;
  d.channels = o.channels;
  d.max_update_rate_hz = o.max_update_rate_hz;
  d.fifo_samples = o.fifo_samples;
  d.has_true_position = has_true_position;
  return d;
}

}  // namespace spmscan::driver_options
