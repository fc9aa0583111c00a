// dac_frame_options.cpp: reading "driver.options.dac" into a FrameConfig, every field checked
// against what the DAC family has (dac_spec) before anything is taken.
#include "drivers/dac_frame_options.hpp"

#include <cmath>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using driver_options::Check;

constexpr const char* kAxes[kChannels] = {"x", "y", "z"};
constexpr const char* kPath = "driver.options.dac";

std::string field(const char* key) {
  return std::string(kPath) + "." + key;
}

Check read_type(const nlohmann::json& j, DacType* type) {
  std::string name;
  if (auto e = driver_options::read_string(j, "type", kPath, &name)) return e;
  for (DacType t : {DacType::kAd5791, DacType::kAd5686, DacType::kDac8568})
    if (name == dac_spec(t).name) {
      *type = t;
      return std::nullopt;
    }
  return ParamError{field("type"), "\"" + name + "\"", "one of ad5791, ad5686, dac8568", {}};
}

Check read_bits(const nlohmann::json& j, FrameConfig* f) {
  const DacSpec& s = dac_spec(f->type);
  std::uint64_t bits = static_cast<std::uint64_t>(s.bits[2]);
  if (auto e = driver_options::read_uint(j, "bits", kPath, 1, 64, &bits)) return e;
  for (int b : s.bits)
    if (static_cast<std::uint64_t>(b) == bits) {
      f->bits = b;
      return std::nullopt;
    }
  return ParamError{field("bits"), std::to_string(bits),
                    std::to_string(s.bits[0]) + ", " + std::to_string(s.bits[1]) + ", " +
                        std::to_string(s.bits[2]),
                    std::string("the resolutions of the ") + s.name + " family"};
}

// The DAC8568's prefix and feature bits: 4 bits each, absent on the other families.
Check read_nibble(const nlohmann::json& j, const char* key, const DacSpec& s, std::uint32_t* out) {
  if (!j.contains(key)) return std::nullopt;
  if (!s.has_prefix)
    return ParamError{field(key), j[key].dump(), "absent",
                      std::string("the ") + s.name + " frame has no " + key + " bits"};
  std::uint64_t v = 0;
  if (auto e = driver_options::read_uint(j, key, kPath, 0, 15, &v)) return e;
  *out = static_cast<std::uint32_t>(v);
  return std::nullopt;
}

Check read_mode(const nlohmann::json& j, const DacSpec& s, SpiMode* m) {
  std::uint64_t cpol = m->cpol ? 1 : 0, cpha = m->cpha ? 1 : 0;
  if (auto e = driver_options::read_uint(j, "cpol", kPath, 0, 1, &cpol)) return e;
  if (auto e = driver_options::read_uint(j, "cpha", kPath, 0, 1, &cpha)) return e;
  // The data is sampled on the leading edge (CPHA 0) or the trailing one (CPHA 1); it is a
  // falling edge when the clock idles high and leads (1, 0) or idles low and trails (0, 1).
  if (cpol == cpha)
    return ParamError{field("cpha"), std::to_string(cpha) + " with cpol " + std::to_string(cpol),
                      "(cpol, cpha) = (1, 0) or (0, 1)",
                      std::string("the ") + s.name + " latches data on the SCLK falling edge"};
  m->cpol = cpol == 1;
  m->cpha = cpha == 1;
  return std::nullopt;
}

Check read_command(const nlohmann::json& j, FrameConfig* f) {
  const bool single = f->type == DacType::kAd5791;
  std::string name = single ? "write_dac" : "write_input";
  if (auto e = driver_options::read_string(j, "command", kPath, &name)) return e;
  if (single && name == "write_dac")
    f->command = DacCommand::kWriteDac;
  else if (!single && name == "write_input")
    f->command = DacCommand::kWriteInput;
  else if (!single && name == "write_update")
    f->command = DacCommand::kWriteUpdate;
  else
    return ParamError{field("command"),
                      "\"" + name + "\"",
                      single ? "write_dac" : "one of write_input, write_update",
                      {}};
  return std::nullopt;
}

Check read_update(const nlohmann::json& j, bool ldac_wired, FrameConfig* f) {
  const bool single = f->type == DacType::kAd5791;
  std::string name = ldac_wired ? "ldac" : (single ? "each" : "software");
  if (auto e = driver_options::read_string(j, "update", kPath, &name)) return e;
  const std::string allowed = single ? "one of ldac, each" : "one of ldac, software, each";
  if (name == "ldac")
    f->update = DacUpdate::kLdac;
  else if (name == "software" && !single)
    f->update = DacUpdate::kSoftware;
  else if (name == "each")
    f->update = DacUpdate::kEach;
  else
    return ParamError{field("update"), "\"" + name + "\"", allowed, {}};
  if (f->update == DacUpdate::kLdac && !ldac_wired)
    return ParamError{field("update"), "\"ldac\"", "an LDAC line in driver.options.lines.ldac",
                      "no LDAC line is wired"};
  // Writing the input registers needs a common update; write-and-update needs none.
  const bool deferred = f->command != DacCommand::kWriteUpdate;
  if (!single && deferred == (f->update == DacUpdate::kEach))
    return ParamError{
        field("command"),
        "\"" + std::string(j.value("command", "write_input")) + "\" with update \"" + name + "\"",
        f->update == DacUpdate::kEach ? "write_update" : "write_input",
        "input-register writes need update ldac or software; write_update none"};
  return std::nullopt;
}

Check read_address(const nlohmann::json& j, const DacSpec& s, FrameConfig* f) {
  if (!j.contains("address")) return std::nullopt;
  const std::string path = field("address");
  if (s.addresses == 1)
    return ParamError{path, j["address"].dump(), "absent",
                      std::string("the ") + s.name +
                          " has one channel: one chip per axis, each "
                          "on its own chip select (lines.cs)"};
  static constexpr const char* kKeys[] = {"x", "y", "z"};
  if (auto e = driver_options::check_object(j["address"], path, kKeys)) return e;
  for (int c = 0; c < kChannels; ++c) {
    std::uint64_t a = f->address[c];
    if (auto e = driver_options::read_uint(j["address"], kAxes[c], path, 0, s.addresses - 1, &a))
      return e;
    f->address[c] = static_cast<std::uint32_t>(a);
    for (int k = 0; k < c; ++k)
      if (f->address[k] == f->address[c])
        return ParamError{path + "." + kAxes[c], std::to_string(a), "distinct channels",
                          std::string("also the address of ") + kAxes[k]};
  }
  return std::nullopt;
}

Check read_span(const nlohmann::json& j, const driver_options::OutputOptions& shared,
                FrameConfig* f) {
  const std::string path = field("span_V");
  static constexpr const char* kKeys[] = {"x", "y", "z"};
  if (j.contains("span_V"))
    if (auto e = driver_options::check_object(j["span_V"], path, kKeys)) return e;
  const double full = std::exp2(f->bits) - 1.0;
  for (int c = 0; c < kChannels; ++c) {
    const ChannelInfo& ch = shared.channels[c];
    f->span_V[c] = {ch.min_V, ch.max_V};
    const std::string at = path + "." + kAxes[c];
    if (j.contains("span_V") && j["span_V"].contains(kAxes[c])) {
      const nlohmann::json& v = j["span_V"][kAxes[c]];
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
          !(v[0].get<double>() < v[1].get<double>()))
        return ParamError{
            at, v.dump(), "[lo, hi]: the volts at code 0 and full scale, lo < hi", {}};
      f->span_V[c] = {v[0].get<double>(), v[1].get<double>()};
    }
    if (ch.min_V < f->span_V[c][0] || ch.max_V > f->span_V[c][1])
      return ParamError{at,
                        "[" + check::num(f->span_V[c][0]) + ", " + check::num(f->span_V[c][1]) +
                            "] (code 0 … " + check::num(full) + ")",
                        "a span covering driver.options.channels." + std::string(kAxes[c]) + " [" +
                            check::num(ch.min_V) + ", " + check::num(ch.max_V) + "] V",
                        "the channel's range maps outside the DAC's codes"};
  }
  return std::nullopt;
}

}  // namespace

driver_options::Check read_dac_frame(const nlohmann::json& options,
                                     const driver_options::OutputOptions& shared, bool ldac_wired,
                                     FrameConfig* out) {
  static constexpr const char* kKeys[] = {"type", "bits",   "command", "update",  "cpol",
                                          "cpha", "prefix", "feature", "address", "span_V"};
  if (!options.is_object() || !options.contains("dac") || !options["dac"].is_object())
    return ParamError{
        kPath, options.is_object() && options.contains("dac") ? options["dac"].dump() : "absent",
        "an object with \"type\" (ad5791, ad5686, dac8568)", "required"};
  const nlohmann::json& j = options["dac"];
  if (auto e = driver_options::check_object(j, kPath, kKeys)) return e;
  FrameConfig f;
  if (auto e = read_type(j, &f.type)) return e;
  const DacSpec& s = dac_spec(f.type);
  if (auto e = read_bits(j, &f)) return e;
  if (auto e = read_nibble(j, "prefix", s, &f.prefix)) return e;
  if (auto e = read_nibble(j, "feature", s, &f.feature)) return e;
  if (auto e = read_mode(j, s, &f.mode)) return e;
  if (auto e = read_command(j, &f)) return e;
  if (auto e = read_update(j, ldac_wired, &f)) return e;
  if (auto e = read_address(j, s, &f)) return e;
  if (auto e = read_span(j, shared, &f)) return e;
  *out = f;
  return std::nullopt;
}

}  // namespace spmscan
