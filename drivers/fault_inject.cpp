// fault_inject.cpp: reading the sim driver's fault injection options.
#include "drivers/fault_inject.hpp"

#include <string>

namespace spmscan {
namespace {

constexpr const char* kChannelNames[kChannels] = {"x", "y", "z"};

driver_options::Check read_unreachable(const nlohmann::json& j, const std::string& path,
                                       ChannelMask* reachable) {
  if (!j.contains("unreachable")) return std::nullopt;
  const nlohmann::json& u = j["unreachable"];
  const std::string field = path + ".unreachable";
  const std::string allowed = "a list of distinct channels \"x\", \"y\", \"z\"";
  if (!u.is_array() || u.size() > kChannels) return ParamError{field, u.dump(), allowed, {}};
  ChannelMask m = kAllChannels;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    int c = -1;
    for (int k = 0; k < kChannels; ++k)
      if (u[i].is_string() && u[i].get<std::string>() == kChannelNames[k]) c = k;
    if (c < 0) return ParamError{at, u[i].dump(), allowed, {}};
    const auto bit = channel_bit(static_cast<Channel>(c));
    if (!(m & bit)) return ParamError{at, u[i].dump(), allowed, "given twice"};
    m = static_cast<ChannelMask>(m & ~bit);
  }
  *reachable = m;
  return std::nullopt;
}

}  // namespace

driver_options::Check read_fault_inject(const nlohmann::json& options, FaultInjectOptions* out) {
  static constexpr const char* kKeys[] = {"fault_at_write", "fault_kind", "unreachable"};
  if (!options.is_object() || !options.contains("inject")) return std::nullopt;
  const nlohmann::json& j = options["inject"];
  const std::string path = std::string(driver_options::kRoot) + ".inject";
  if (auto e = driver_options::check_object(j, path, kKeys)) return e;
  if (j.is_null()) return std::nullopt;
  FaultInjectOptions o;
  if (auto e = driver_options::read_uint(j, "fault_at_write", path, 1, 1ull << 53, &o.at_write))
    return e;
  std::string kind = driver_fault_name(o.kind);
  if (auto e = driver_options::read_string(j, "fault_kind", path, &kind)) return e;
  if (!driver_fault_from_name(kind.c_str(), &o.kind) || o.kind == DriverFaultKind::kNone) {
    return ParamError{path + ".fault_kind",
                      kind,
                      std::string("one of ") + driver_fault_names() + " but none",
                      {}};
  }
  if (auto e = read_unreachable(j, path, &o.reachable)) return e;
  *out = o;
  return std::nullopt;
}

}  // namespace spmscan
