// sim_driver.cpp: the sim driver's options, its piezo axes, their sensor, injected faults and the
// record of their true motion.
#include "drivers/sim_driver.hpp"

#include <algorithm>

namespace spmscan {
namespace {

const std::string kPiezoPath = std::string(driver_options::kRoot) + ".piezo";

const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json none;
  return j.is_object() && j.contains(key) ? j.at(key) : none;
}

// "play": {"thresholds_V": [...], "weights_nm_per_V": [...]}, a Prandtl–Ishlinskii bank.
driver_options::Check read_play(const nlohmann::json& piezo, PlayConfig* c) {
  const std::string path = kPiezoPath + ".play";
  const nlohmann::json& j = member(piezo, "play");
  static constexpr const char* kKeys[] = {"thresholds_V", "weights_nm_per_V"};
  if (auto e = driver_options::check_object(j, path, kKeys)) return e;
  if (auto e = driver_options::read_numbers(j, "thresholds_V", path, kMaxPlayOperators,
                                            &c->thresholds_V))
    return e;
  return driver_options::read_numbers(j, "weights_nm_per_V", path, kMaxPlayOperators,
                                      &c->weights_nm_per_V);
}

// "relays": {"up_V": [...], "down_V": [...], "weights_nm": [...]}, discrete hysterons.
driver_options::Check read_relays(const nlohmann::json& piezo, RelayConfig* c) {
  const std::string path = kPiezoPath + ".relays";
  const nlohmann::json& j = member(piezo, "relays");
  static constexpr const char* kKeys[] = {"up_V", "down_V", "weights_nm"};
  if (auto e = driver_options::check_object(j, path, kKeys)) return e;
  if (auto e = driver_options::read_numbers(j, "up_V", path, kMaxRelays, &c->up_V)) return e;
  if (auto e = driver_options::read_numbers(j, "down_V", path, kMaxRelays, &c->down_V)) return e;
  return driver_options::read_numbers(j, "weights_nm", path, kMaxRelays, &c->weights_nm);
}

// "creep": a boolean (the default power law on or off) or {"enabled", "law": "power" | "log",
// "gamma_per_decade", "exponent", "t0_s"}; the cross-field bounds are SimPiezo::make's.
driver_options::Check read_creep(const nlohmann::json& piezo, CreepConfig* c) {
  const std::string path = kPiezoPath + ".creep";
  const nlohmann::json& j = member(piezo, "creep");
  if (j.is_null()) return std::nullopt;
  // Neither a boolean nor an object: read_bool's error ("true or false", the common form).
  if (!j.is_object()) return driver_options::read_bool(piezo, "creep", kPiezoPath, &c->enabled);
  static constexpr const char* kKeys[] = {"enabled", "law", "gamma_per_decade", "exponent", "t0_s"};
  if (auto e = driver_options::check_object(j, path, kKeys)) return e;
  c->enabled = true;
  if (auto e = driver_options::read_bool(j, "enabled", path, &c->enabled)) return e;
  std::string law = c->law == CreepLaw::kLog ? "log" : "power";
  if (auto e = driver_options::read_string(j, "law", path, &law)) return e;
  if (law != "power" && law != "log") {
    return ParamError{path + ".law", "\"" + law + "\"", "\"power\" or \"log\"", {}};
  }
  c->law = law == "log" ? CreepLaw::kLog : CreepLaw::kPower;
  if (auto e =
          driver_options::read_number(j, "gamma_per_decade", path, 0.0, 0.2, &c->gamma_per_decade))
    return e;
  if (auto e = driver_options::read_number(j, "exponent", path, kMinCreepExponent,
                                           kMaxCreepExponent, &c->exponent))
    return e;
  return driver_options::read_number(j, "t0_s", path, 1e-4, 100.0, &c->t0_s);
}

// "self_heating": a boolean (the sim's tube-scanner defaults, Y expanding opposite to X) or
// {"enabled", "joule_per_nm_V", "tube_heat_capacity_J_per_K", …, "tube_nm_per_K": [x, y],
// "housing_nm_per_K": [x, y]}; the bounds are lib/sim's (SimPiezo::make), named under this path.
driver_options::Check read_self_heating(const nlohmann::json& piezo, SelfHeatingConfig* x,
                                        SelfHeatingConfig* y) {
  const std::string path = kPiezoPath + ".self_heating";
  const nlohmann::json& j = member(piezo, "self_heating");
  x->enabled = false;
  if (!j.is_null() && !j.is_object()) {
    if (auto e = driver_options::read_bool(piezo, "self_heating", kPiezoPath, &x->enabled))
      return e;
  } else if (!j.is_null()) {
    static constexpr const char* kKeys[] = {"enabled",
                                            "joule_per_nm_V",
                                            "tube_heat_capacity_J_per_K",
                                            "tube_to_housing_W_per_K",
                                            "housing_heat_capacity_J_per_K",
                                            "housing_to_ambient_W_per_K",
                                            "tube_nm_per_K",
                                            "housing_nm_per_K"};
    if (auto e = driver_options::check_object(j, path, kKeys)) return e;
    x->enabled = true;
    if (auto e = driver_options::read_bool(j, "enabled", path, &x->enabled)) return e;
    const std::pair<const char*, double*> scalars[] = {
        {"joule_per_nm_V", &x->joule_per_nm_V},
        {"tube_heat_capacity_J_per_K", &x->tube_heat_capacity_J_per_K},
        {"tube_to_housing_W_per_K", &x->tube_to_housing_W_per_K},
        {"housing_heat_capacity_J_per_K", &x->housing_heat_capacity_J_per_K},
        {"housing_to_ambient_W_per_K", &x->housing_to_ambient_W_per_K}};
    for (const auto& [key, out] : scalars)
      if (auto e = driver_options::read_number(j, key, path, -1e300, 1e300, out)) return e;
  }
  *y = *x;
  y->tube_nm_per_K = -x->tube_nm_per_K;
  y->housing_nm_per_K = -x->housing_nm_per_K;
  const std::pair<const char*, double SelfHeatingConfig::*> per_axis[] = {
      {"tube_nm_per_K", &SelfHeatingConfig::tube_nm_per_K},
      {"housing_nm_per_K", &SelfHeatingConfig::housing_nm_per_K}};
  for (const auto& [key, field] : per_axis) {
    if (!j.is_object() || !j.contains(key)) continue;
    std::vector<double> xy;
    if (auto e = driver_options::read_numbers(j, key, path, 2, &xy)) return e;
    if (xy.size() != 2) {
      return ParamError{path + "." + key,
                        std::to_string(xy.size()) + " numbers",
                        "[x, y]: two numbers, nm/K",
                        {}};
    }
    x->*field = xy[0];
    y->*field = xy[1];
  }
  return std::nullopt;
}

}  // namespace

SimDriver::SimDriver()
    : EmulatedDac("sim", {"record_path", "queue_samples", "piezo", "sensor", "inject"}, true) {}

driver_options::Check SimDriver::configure_device(const nlohmann::json& options,
                                                  const driver_options::OutputOptions& shared,
                                                  double sample_rate_hz) {
  using driver_options::kRoot;
  std::string record_path;
  if (auto e = driver_options::read_string(options, "record_path", kRoot, &record_path)) return e;
  if (!record_path.empty())
    if (auto e = driver_options::check_file_path(std::string(kRoot) + ".record_path", record_path))
      return e;
  std::size_t queue = 0;
  if (auto e = driver_options::read_queue_samples(options, shared.fifo_samples, &queue)) return e;

  SensorOptions sensor;
  if (auto e = read_sensor(options, &sensor)) return e;
  FaultInjectOptions inject;
  if (auto e = read_fault_inject(options, &inject)) return e;

  const nlohmann::json& piezo = member(options, "piezo");
  static constexpr const char* kPiezoKeys[] = {"creep", "drift",  "mechanics",
                                               "play",  "relays", "self_heating"};
  if (auto e = driver_options::check_object(piezo, kPiezoPath, kPiezoKeys)) return e;
  bool drift = false, mechanics = true;
  if (auto e = driver_options::read_bool(piezo, "drift", kPiezoPath, &drift)) return e;
  if (auto e = driver_options::read_bool(piezo, "mechanics", kPiezoPath, &mechanics)) return e;

  PiezoConfig c;
  c.creep.enabled = false;
  if (auto e = read_creep(piezo, &c.creep)) return e;
  SelfHeatingConfig heat_y;
  if (auto e = read_self_heating(piezo, &c.self_heating, &heat_y)) return e;
  if (auto e = read_play(piezo, &c.play)) return e;
  if (auto e = read_relays(piezo, &c.relays)) return e;
  c.sample_rate_Hz = sample_rate_hz;
  c.drift.enabled = drift;
  c.noise.enabled = false;  // sensor noise only: the true displacement is noise-free
  if (!mechanics) c.mechanics.order = 0;
  PiezoConfig cy = c;
  cy.self_heating = heat_y;
  auto x = SimPiezo::make(c);
  auto y = x ? SimPiezo::make(cy) : x;
  for (const auto* r : {&x, &y}) {
    if (!*r) {
      ParamError e = r->error();
      e.field = kPiezoPath + "." + e.field;
      return e;
    }
  }

  // Everything is valid: only now does the driver change.
  piezo_ = c;
  piezo_y_ = cy;
  y_.emplace(std::move(y.value()));  // the same axis but for the sign of its expansion
  x_.emplace(std::move(x.value()));
  true_x_.assign(shared.fifo_samples, 0.0);
  true_y_.assign(shared.fifo_samples, 0.0);
  for (auto& h : hold_)
    h.assign(shared.fifo_samples, 0.0);
  sensor_options_ = sensor;
  sensor_ = {PositionSensor(sensor, 0, sample_rate_hz), PositionSensor(sensor, 1, sample_rate_hz)};
  inject_ = inject;
  inputs_.configure(shared.fifo_samples, 2);  // the engine drains them after every write
  record_path_ = record_path;
  queue_ = record_path.empty() ? nullptr : std::make_unique<IoQueue>(queue);
  return std::nullopt;
}

DriverCode SimDriver::open(std::string* error) {
  if (queue_) {
    const record_format::Header h{piezo_.sample_rate_Hz, record_format::kHasTruePosition};
    auto sink = open_record_file(record_path_, RecordFormat::kBinary, h, error);
    if (!sink) return DriverCode::kDeviceError;
    queue_->start(std::move(sink));
  }
  x_->reset_at(assumed_[0]);
  y_->reset_at(assumed_[1]);
  held_ = assumed_;
  assumed_ = {};
  const Position p{x_->true_displacement(), y_->true_displacement()};
  position_.store(p);
  sensor_[0].reset(p.x_nm);
  sensor_[1].reset(p.y_nm);
  sensed_.store({p.x_nm + sensor_options_.offset_nm, p.y_nm + sensor_options_.offset_nm});
  inputs_.clear();
  writes_ = 0;
  reachable_ = kAllChannels;
  fault_.reset();
  return DriverCode::kOk;
}

void SimDriver::declare(DriverInfo* info) const {
  info->inputs = {{"sensor_x", "nm"}, {"sensor_y", "nm"}};
  info->input_latency_samples = 0;
  info->has_position_sensor = true;
  info->sensor_input_x = 0;
  info->sensor_input_y = 1;
  info->can_read_back = true;
}

DriverCode SimDriver::output(const OutputBlock& block, std::size_t n) noexcept {
  // Refuse before stepping: a refused block must leave the physics untouched.
  if (queue_) {
    if (queue_->failed()) return DriverCode::kDeviceError;
    if (queue_->free_space() < n) return DriverCode::kQueueFull;
  }
  if (++writes_ == inject_.at_write) {  // the injected event: from this block on
    reachable_ = inject_.reachable;
    fault_ = DriverFault{inject_.kind, inject_.reachable, block.first_sample};
  }
  const std::span<double> tx(true_x_.data(), n), ty(true_y_.data(), n);
  x_->step_block(drive(0, block, n), tx);
  y_->step_block(drive(1, block, n), ty);
  for (int c = 0; c < kChannels; ++c)
    if (reachable_ & channel_bit(static_cast<Channel>(c))) held_[c] = block.volts[c][n - 1];
  position_.store({tx[n - 1], ty[n - 1]});
  sense(block.first_sample, n);
  return queue_ ? queue_->try_submit(block, tx, ty) : DriverCode::kOk;
}

// Channel c's drive for this block: the block's, or the held value when c is unreachable.
std::span<const double> SimDriver::drive(int c, const OutputBlock& block, std::size_t n) noexcept {
  if (reachable_ & channel_bit(static_cast<Channel>(c))) return block.volts[c].first(n);
  std::fill_n(hold_[c].begin(), n, held_[c]);
  return {hold_[c].data(), n};
}

// The sensor reading of every sample of the block just stepped, as input rows.
void SimDriver::sense(std::uint64_t first, std::size_t n) noexcept {
  double row[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    row[0] = sensor_[0].step(true_x_[i], first + i);
    row[1] = sensor_[1].step(true_y_[i], first + i);
    inputs_.push(first + i, row);
  }
  sensed_.store({row[0], row[1]});
}

DriverCode SimDriver::close(std::string* error) {
  if (!queue_) return DriverCode::kOk;
  const DriverCode c = queue_->stop();
  if (c != DriverCode::kOk) *error = queue_->last_error();
  return c;
}

std::string SimDriver::device_error() const {
  return queue_ ? queue_->last_error() : std::string();
}

void SimDriver::assume_outputs(const std::array<double, kChannels>& volts) {
  assumed_ = volts;
}

bool SimDriver::read_back(std::array<double, kChannels>* volts) {
  if (!x_) return false;  // unconfigured
  *volts = held_;
  return true;
}

std::size_t SimDriver::read_inputs(const InputRows& into) noexcept {
  return inputs_.drain(into);
}

bool SimDriver::poll_fault(DriverFault* fault) noexcept {
  if (!fault_) return false;
  *fault = *fault_;
  fault_.reset();
  return true;
}

bool SimDriver::sensor_position(double* x_nm, double* y_nm) const noexcept {
  Position p;
  while (!sensed_.try_load(&p)) {
  }
  *x_nm = p.x_nm;
  *y_nm = p.y_nm;
  return true;
}

bool SimDriver::true_position(double* x_nm, double* y_nm) const noexcept {
  Position p;
  while (!position_.try_load(&p)) {
  }
  *x_nm = p.x_nm;
  *y_nm = p.y_nm;
  return true;
}

}  // namespace spmscan
