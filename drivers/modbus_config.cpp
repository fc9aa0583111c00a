// modbus_config.cpp: reading and checking the Modbus driver's options; the volts ↔ counts and
// counts ↔ register words conversions.
#include "drivers/modbus_config.hpp"

#include <algorithm>
#include <cmath>

#include "model/param_check.hpp"

namespace spmscan::modbus {
namespace {

using driver_options::Check;
using driver_options::kRoot;
namespace opt = driver_options;

constexpr const char* kChannelNames[kChannels] = {"x", "y", "z"};
constexpr const char* kStatusNames[kStatusKinds] = {"amplifier_enable", "over_temperature",
                                                    "comms_watchdog"};
constexpr int kStatusFaultWhen[kStatusKinds] = {0, 1, 1};  // enable off, hot, watchdog fired

std::string join(const std::string& a, const char* b) {
  return a + "." + b;
}

const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json none;
  return j.is_object() && j.contains(key) ? j.at(key) : none;
}

// The counts a register of this width and signedness holds.
void register_range(const ChannelMap& m, std::int64_t* lo, std::int64_t* hi) {
  const int bits = 16 * m.words;
  *lo = m.is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
  *hi = m.is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
}

Check read_int(const nlohmann::json& j, const char* key, const std::string& path, std::int64_t lo,
               std::int64_t hi, std::int64_t* out) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j.at(key);
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number() || v.get<double>() != std::floor(v.get<double>()) ||
      v.get<double>() < static_cast<double>(lo) || v.get<double>() > static_cast<double>(hi))
    return ParamError{join(path, key), v.dump(), allowed, {}};
  *out = static_cast<std::int64_t>(v.get<double>());
  return std::nullopt;
}

Check read_choice(const nlohmann::json& j, const char* key, const std::string& path,
                  std::initializer_list<const char*> choices, int* out) {
  std::string s;
  if (auto e = opt::read_string(j, key, path, &s)) return e;
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  std::string allowed;
  int i = 0;
  for (const char* c : choices) {
    if (s == c) {
      *out = i;
      return std::nullopt;
    }
    allowed += (allowed.empty() ? "" : " or ") + std::string("\"") + c + "\"";
    ++i;
  }
  return ParamError{join(path, key), "\"" + s + "\"", allowed, {}};
}

Check read_transport(const nlohmann::json& j, Config* c) {
  static constexpr const char* kKeys[] = {"type", "host",   "port",      "device",
                                          "baud", "parity", "data_bits", "stop_bits"};
  const std::string path = join(kRoot, "transport");
  if (j.is_null())
    return ParamError{path, "absent", "an object with \"type\": \"tcp\" or \"rtu\"", {}};
  if (auto e = opt::check_object(j, path, kKeys)) return e;
  int type = -1;
  if (auto e = read_choice(j, "type", path, {"tcp", "rtu"}, &type)) return e;
  if (type < 0) return ParamError{join(path, "type"), "absent", "\"tcp\" or \"rtu\"", {}};
  c->transport = type == 0 ? Transport::kTcp : Transport::kRtu;
  std::int64_t v = c->port;
  if (auto e = opt::read_string(j, "host", path, &c->host)) return e;
  if (auto e = read_int(j, "port", path, 1, 65535, &v)) return e;
  c->port = static_cast<int>(v);
  if (auto e = opt::read_string(j, "device", path, &c->device)) return e;
  if (c->transport == Transport::kRtu && c->device.empty())
    return ParamError{join(path, "device"), "\"\"", "a serial device path (/dev/ttyUSB0)", {}};
  if (c->transport == Transport::kTcp && c->host.empty())
    return ParamError{join(path, "host"), "\"\"", "a host name or address", {}};
  v = c->baud;
  if (auto e = read_int(j, "baud", path, 300, 4000000, &v)) return e;
  c->baud = static_cast<int>(v);
  int parity = 0;
  if (auto e = read_choice(j, "parity", path, {"N", "E", "O"}, &parity)) return e;
  c->parity = "NEO"[parity];
  v = c->data_bits;
  if (auto e = read_int(j, "data_bits", path, 5, 8, &v)) return e;
  c->data_bits = static_cast<int>(v);
  v = c->stop_bits;
  if (auto e = read_int(j, "stop_bits", path, 1, 2, &v)) return e;
  c->stop_bits = static_cast<int>(v);
  return std::nullopt;
}

Check read_scaling(const nlohmann::json& j, const std::string& path, ChannelMap* m) {
  if (auto e = opt::read_number(j, "min_V", path, -1e4, 1e4, &m->min_V)) return e;
  if (auto e = opt::read_number(j, "max_V", path, -1e4, 1e4, &m->max_V)) return e;
  if (!(m->max_V > m->min_V))
    return check::bad(join(path, "max_V"), m->max_V, "> min_V (" + check::num(m->min_V) + ")");
  std::int64_t lo = 0, hi = 0;
  register_range(*m, &lo, &hi);
  m->min_count = lo;
  m->max_count = hi;
  const std::string why = "the scaling must map [min_V, max_V] inside the register's range";
  for (const char* k : {"min_count", "max_count"}) {
    if (auto e = read_int(j, k, path, lo, hi, k[1] == 'i' ? &m->min_count : &m->max_count)) {
      e->reason = why + " (" + std::to_string(16 * m->words) + "-bit " +
                  (m->is_signed ? "signed" : "unsigned") + ")";
      return e;
    }
  }
  if (m->min_count == m->max_count)
    return ParamError{join(path, "max_count"), std::to_string(m->max_count), "≠ min_count", why};
  m->park_V = std::clamp(0.0, m->min_V, m->max_V);
  return opt::read_number(j, "park_V", path, m->min_V, m->max_V, &m->park_V);
}

Check read_channel(const nlohmann::json& j, const std::string& path, ChannelMap* m) {
  static constexpr const char* kKeys[] = {"address", "words",     "word_order", "signed", "min_V",
                                          "max_V",   "min_count", "max_count",  "park_V"};
  if (j.is_null()) return std::nullopt;  // not mapped
  if (auto e = opt::check_object(j, path, kKeys)) return e;
  m->mapped = true;
  std::int64_t v = -1;
  if (auto e = read_int(j, "address", path, 0, kMaxAddress, &v)) return e;
  if (v < 0) return ParamError{join(path, "address"), "absent", "an integer in [0, 65535]", {}};
  m->address = static_cast<std::uint32_t>(v);
  v = 1;
  if (auto e = read_int(j, "words", path, 1, 2, &v)) return e;
  m->words = static_cast<int>(v);
  if (m->address + m->words - 1 > kMaxAddress) {
    return ParamError{join(path, "address"), std::to_string(m->address),
                      "≤ " + std::to_string(kMaxAddress + 1 - m->words),
                      "address + words − 1 overflows the register space 0 … 65535"};
  }
  int order = 0;
  if (auto e = read_choice(j, "word_order", path, {"big", "little"}, &order)) return e;
  m->order = order == 0 ? WordOrder::kBig : WordOrder::kLittle;
  if (auto e = opt::read_bool(j, "signed", path, &m->is_signed)) return e;
  return read_scaling(j, path, m);
}

Check check_overlap(const Config& c) {
  for (int a = 0; a < kChannels; ++a) {
    for (int b = a + 1; b < kChannels; ++b) {
      const ChannelMap &p = c.channels[a], &q = c.channels[b];
      if (!p.mapped || !q.mapped) continue;
      if (p.address < q.address + q.words && q.address < p.address + p.words) {
        return ParamError{join(join(join(kRoot, "channels"), kChannelNames[b]), "address"),
                          std::to_string(q.address), "registers not used by another channel",
                          std::string("overlaps channel ") + kChannelNames[a] + "'s registers " +
                              std::to_string(p.address) + " … " +
                              std::to_string(p.address + p.words - 1)};
      }
    }
  }
  return std::nullopt;
}

Check read_channels(const nlohmann::json& j, Config* c) {
  const std::string path = join(kRoot, "channels");
  if (auto e = opt::check_object(j, path, kChannelNames)) return e;
  bool any = false;
  for (int k = 0; k < kChannels; ++k) {
    if (auto e = read_channel(member(j, kChannelNames[k]), join(path, kChannelNames[k]),
                              &c->channels[k]))
      return e;
    any = any || c->channels[k].mapped;
  }
  if (!any) return ParamError{path, j.dump(), "at least one of x, y, z mapped to a register", {}};
  return check_overlap(*c);
}

Check read_status_bit(const nlohmann::json& j, const std::string& path, int kind, StatusBit* s) {
  static constexpr const char* kKeys[] = {"table", "address", "bit", "fault_when"};
  if (j.is_null()) return std::nullopt;
  if (auto e = opt::check_object(j, path, kKeys)) return e;
  s->used = true;
  int table = 1;
  if (auto e = read_choice(j, "table", path, {"holding", "input"}, &table)) return e;
  s->table = table == 0 ? Table::kHolding : Table::kInput;
  std::int64_t v = -1;
  if (auto e = read_int(j, "address", path, 0, kMaxAddress, &v)) return e;
  if (v < 0) return ParamError{join(path, "address"), "absent", "an integer in [0, 65535]", {}};
  s->address = static_cast<std::uint32_t>(v);
  v = 0;
  if (auto e = read_int(j, "bit", path, 0, 15, &v)) return e;
  s->bit = static_cast<int>(v);
  v = kStatusFaultWhen[kind];
  if (auto e = read_int(j, "fault_when", path, 0, 1, &v)) return e;
  s->fault_when = static_cast<int>(v);
  return std::nullopt;
}

Check read_status(const nlohmann::json& j, Config* c) {
  static constexpr const char* kKeys[] = {"amplifier_enable", "over_temperature", "comms_watchdog",
                                          "poll_hz"};
  const std::string path = join(kRoot, "status");
  if (auto e = opt::check_object(j, path, kKeys)) return e;
  for (int k = 0; k < kStatusKinds; ++k) {
    StatusBit& s = c->status[k];
    if (auto e = read_status_bit(member(j, kStatusNames[k]), join(path, kStatusNames[k]), k, &s))
      return e;
    for (int ch = 0; s.used && s.table == Table::kHolding && ch < kChannels; ++ch) {
      const ChannelMap& m = c->channels[ch];
      if (m.mapped && s.address >= m.address && s.address < m.address + m.words)
        return ParamError{join(join(path, kStatusNames[k]), "address"), std::to_string(s.address),
                          "a register that is not a set-point",
                          std::string("overlaps channel ") + kChannelNames[ch] + "'s set-point"};
    }
  }
  return opt::read_number(j, "poll_hz", path, 0.1, 1000.0, &c->status_poll_hz);
}

Check read_timing(const nlohmann::json& o, double sample_rate_hz, Config* c) {
  if (auto e =
          opt::read_number(o, "update_rate_hz", kRoot, 1.0, kMaxUpdateRateHz, &c->update_rate_hz))
    return e;
  if (auto e = opt::read_number(o, "response_timeout_s", kRoot, 1e-3, 10.0, &c->response_timeout_s))
    return e;
  const nlohmann::json& r = member(o, "reconnect");
  static constexpr const char* kKeys[] = {"initial_s", "max_s"};
  const std::string path = join(kRoot, "reconnect");
  if (auto e = opt::check_object(r, path, kKeys)) return e;
  if (auto e = opt::read_number(r, "initial_s", path, 1e-3, 10.0, &c->reconnect_initial_s))
    return e;
  if (auto e =
          opt::read_number(r, "max_s", path, c->reconnect_initial_s, 60.0, &c->reconnect_max_s))
    return e;
  std::uint64_t fifo = c->fifo_samples;
  if (auto e = opt::read_uint(o, "fifo_samples", kRoot, 16, 1u << 20, &fifo)) return e;
  c->fifo_samples = static_cast<std::uint32_t>(fifo);
  if (auto e = opt::read_bool(o, "read_back", kRoot, &c->read_back)) return e;
  (void)sample_rate_hz;
  return std::nullopt;
}

}  // namespace

Result<Config> read_config(const nlohmann::json& options, double sample_rate_hz) {
  static constexpr const char* kKeys[] = {"transport", "slave",          "channels",
                                          "status",    "update_rate_hz", "response_timeout_s",
                                          "reconnect", "fifo_samples",   "read_back"};
  if (auto e = opt::check_object(options, kRoot, kKeys)) return *e;
  Config c;
  if (auto e = read_transport(member(options, "transport"), &c)) return *e;
  std::int64_t slave = c.slave;
  if (auto e = read_int(options, "slave", kRoot, kMinSlave, kMaxSlave, &slave)) {
    e->reason = "a unicast slave id (0 is broadcast, 248 … 255 reserved)";
    return *e;
  }
  c.slave = static_cast<int>(slave);
  if (auto e = read_channels(member(options, "channels"), &c)) return *e;
  if (auto e = read_status(member(options, "status"), &c)) return *e;
  if (auto e = read_timing(options, sample_rate_hz, &c)) return *e;
  if (auto e = driver_options::check_rate(
          "update_rate_hz", c.update_rate_hz, sample_rate_hz,
          "the bus takes set-points at this rate at most; lower the sample rate"))
    return *e;
  return c;
}

std::int64_t to_counts(const ChannelMap& m, double volts) noexcept {
  const double v = std::clamp(volts, m.min_V, m.max_V);
  const double span = static_cast<double>(m.max_count - m.min_count);
  const double c = static_cast<double>(m.min_count) + (v - m.min_V) * span / (m.max_V - m.min_V);
  return static_cast<std::int64_t>(std::llround(c));
}

double to_volts(const ChannelMap& m, std::int64_t counts) noexcept {
  const double span = static_cast<double>(m.max_count - m.min_count);
  return m.min_V + static_cast<double>(counts - m.min_count) * (m.max_V - m.min_V) / span;
}

void to_words(const ChannelMap& m, std::int64_t counts, std::uint16_t* words) noexcept {
  const auto u = static_cast<std::uint32_t>(counts);  // two's complement for signed
  if (m.words == 1) {
    words[0] = static_cast<std::uint16_t>(u);
    return;
  }
  const auto hi = static_cast<std::uint16_t>(u >> 16), lo = static_cast<std::uint16_t>(u);
  words[0] = m.order == WordOrder::kBig ? hi : lo;
  words[1] = m.order == WordOrder::kBig ? lo : hi;
}

std::int64_t from_words(const ChannelMap& m, const std::uint16_t* words) noexcept {
  if (m.words == 1)
    return m.is_signed ? static_cast<std::int16_t>(words[0]) : std::int64_t{words[0]};
  const std::uint32_t hi = m.order == WordOrder::kBig ? words[0] : words[1];
  const std::uint32_t lo = m.order == WordOrder::kBig ? words[1] : words[0];
  const std::uint32_t u = (hi << 16) | lo;
  return m.is_signed ? static_cast<std::int32_t>(u) : std::int64_t{u};
}

DriverInfo info(const Config& c) {
  DriverInfo d;
  d.name = "modbus";
  for (int k = 0; k < kChannels; ++k) {
    const ChannelMap& m = c.channels[k];
    if (!m.mapped) continue;  // an unmapped channel keeps the defaults: it goes nowhere
    const double counts = std::abs(static_cast<double>(m.max_count - m.min_count));
    d.channels[k] = {m.min_V, m.max_V, m.park_V, (m.max_V - m.min_V) / counts};
  }
  d.max_update_rate_hz = c.update_rate_hz;
  d.fifo_samples = c.fifo_samples;
  d.can_read_back = c.read_back;
  return d;
}

}  // namespace spmscan::modbus
