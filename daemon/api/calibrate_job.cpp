// calibrate_job.cpp: the calibration run's thread — play each axis, identify, build, save.
#include "api/calibrate_job.hpp"

#include <algorithm>
#include <cmath>

#include "api/calibrate_profile.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

constexpr const char* kAxisNames[2] = {"x", "y"};
// The share of the progress bar the plays take (the rest: the fits, an axis each).
constexpr double kPlayShare = 0.9;
// Sensor rows that may be missing (NaN: none came in time) before the record is refused.
constexpr double kMaxMissingFraction = 0.01;

// The sensor record of one axis with isolated gaps held at the last reading.
Result<std::vector<double>> sensor_record(const std::vector<double>& raw, const char* axis) {
  std::vector<double> y(raw);
  std::size_t missing = 0;
  double last = std::nan("");
  for (double& v : y) {
    if (std::isfinite(v)) {
      last = v;
      continue;
    }
    ++missing;
    v = last;
  }
  const std::string field = std::string("sensor_") + axis + "_nm";
  if (static_cast<double>(missing) > kMaxMissingFraction * static_cast<double>(y.size())) {
    return ParamError{field, std::to_string(missing) + " of " + std::to_string(y.size()),
                      "at most 1 % of the samples without a sensor reading", ""};
  }
  if (!y.empty() && !std::isfinite(y.front())) {
    const auto first = std::find_if(y.begin(), y.end(), [](double v) { return std::isfinite(v); });
    if (first == y.end()) return ParamError{field, "no reading", "a sensor reading per sample", ""};
    std::fill(y.begin(), first, *first);
  }
  return y;
}

const char* stage_at(const CalibSequence& s, std::uint64_t sample) {
  for (const CalibSegment& g : s.segments)
    if (sample < g.end) return calib_segment_kind_name(g.kind);
  return "park";
}

}  // namespace

const char* calib_state_name(CalibState s) {
  switch (s) {
    case CalibState::kIdle:
      return "idle";
    case CalibState::kRunning:
      return "running";
    case CalibState::kIdentifying:
      return "identifying";
    case CalibState::kDone:
      return "done";
    case CalibState::kFailed:
      return "failed";
    case CalibState::kCancelled:
      return "cancelled";
  }
  return "?";
}

std::size_t CalibPlan::samples() const {
  std::size_t n = 0;
  for (const auto& a : axes)
    n += a.sequence.drive.size();
  return n;
}

double CalibPlan::duration_s() const {
  return sample_rate_hz > 0 ? static_cast<double>(samples()) / sample_rate_hz : 0.0;
}

CalibJob::~CalibJob() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

bool CalibJob::begin(CalibPlan plan, CalibSave save) {
  bool expected = false;
  if (!busy_.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) return false;
  if (thread_.joinable()) thread_.join();  // the last run's thread, finished
  cancel_.store(false, std::memory_order_release);
  {
    const std::lock_guard lock(mu_);
    state_ = CalibState::kRunning;
    profile_ = plan.profile;
    error_.clear();
    stage_ = "start";
    axis_ = -1;
    playing_.reset();
    played_before_ = 0;
    samples_ = plan.samples();
    axes_ = static_cast<int>(plan.axes.size());
    identified_ = 0;
    duration_s_ = plan.duration_s();
    started_ = std::chrono::steady_clock::now();
    result_ = json::object();
  }
  thread_ = std::thread([this, plan = std::move(plan), save = std::move(save)]() mutable {
    run(std::move(plan), std::move(save));
    busy_.store(false, std::memory_order_release);
  });
  return true;
}

bool CalibJob::cancel() {
  if (!busy_.load(std::memory_order_acquire)) return false;
  cancel_.store(true, std::memory_order_release);
  std::shared_ptr<engine::PlayBuffer> p;
  {
    const std::lock_guard lock(mu_);
    p = playing_;
  }
  if (p) {
    const auto o = p->outcome.load(std::memory_order_acquire);
    if (o == engine::PlayOutcome::kPending || o == engine::PlayOutcome::kRunning) player_->stop();
  }
  return true;
}

void CalibJob::finish(CalibState s, const std::string& error) {
  const std::lock_guard lock(mu_);
  state_ = s;
  error_ = error;
  stage_ = calib_state_name(s);
  axis_ = -1;
  playing_.reset();
  ended_ = std::chrono::steady_clock::now();
}

// Plays one axis and returns its sensor record; an error ends the run (cancelled: empty error).
Result<std::vector<double>> CalibJob::play(const CalibAxisPlan& a, const CalibPlan& plan,
                                           std::size_t played_before) {
  auto buf = std::make_shared<engine::PlayBuffer>();
  const std::size_t n = a.sequence.drive.size();
  std::vector<double>& mine = a.axis == 0 ? buf->x_V : buf->y_V;
  std::vector<double>& other = a.axis == 0 ? buf->y_V : buf->x_V;
  mine = a.sequence.drive;
  other.assign(n, a.other_hold_V);
  buf->sensor_x_nm.assign(n, std::nan(""));
  buf->sensor_y_nm.assign(n, std::nan(""));
  {
    const std::lock_guard lock(mu_);
    axis_ = a.axis;
    stage_ = "move";
    played_before_ = played_before;
    playing_ = buf;
  }
  if (cancel_.load(std::memory_order_acquire)) return ParamError{};
  if (auto r = player_->start(buf); !r) return r.error();
  const double limit_s = static_cast<double>(n) / plan.sample_rate_hz + plan.play_margin_s;
  const auto t0 = std::chrono::steady_clock::now();
  const auto poll = std::chrono::duration<double>(plan.poll_s);
  bool stopping = false;
  for (;;) {
    const auto o = buf->outcome.load(std::memory_order_acquire);
    if (o != engine::PlayOutcome::kPending && o != engine::PlayOutcome::kRunning) break;
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!stopping && (cancel_.load(std::memory_order_acquire) || waited > limit_s)) {
      player_->stop();
      stopping = true;
    }
    {
      const std::lock_guard lock(mu_);
      stage_ = stage_at(a.sequence, buf->played.load(std::memory_order_relaxed));
    }
    std::this_thread::sleep_for(poll);
  }
  const auto o = buf->outcome.load(std::memory_order_acquire);
  if (cancel_.load(std::memory_order_acquire)) return ParamError{};
  const std::string axis = kAxisNames[a.axis];
  if (o == engine::PlayOutcome::kFault) {
    return ParamError{"play." + axis, "fault", "a play without a fault",
                      "a fault latched during the play; the outputs parked (status.get fault)"};
  }
  if (o != engine::PlayOutcome::kDone) {
    return ParamError{
        "play." + axis, engine::play_outcome_name(o), "done",
        stopping ? "the play did not finish in time and was stopped" : "scan.stop ended the play"};
  }
  return sensor_record(a.axis == 0 ? buf->sensor_x_nm : buf->sensor_y_nm, kAxisNames[a.axis]);
}

void CalibJob::run(CalibPlan plan, CalibSave save) {
  std::array<std::vector<double>, 2> sensor;
  std::size_t played = 0;
  for (const CalibAxisPlan& a : plan.axes) {
    auto r = play(a, plan, played);
    if (cancel_.load(std::memory_order_acquire)) return finish(CalibState::kCancelled);
    if (!r) return finish(CalibState::kFailed, r.error().message());
    sensor[static_cast<std::size_t>(a.axis)] = std::move(r.value());
    played += a.sequence.drive.size();
  }
  {
    const std::lock_guard lock(mu_);
    state_ = CalibState::kIdentifying;
    playing_.reset();
    played_before_ = samples_;
  }
  std::array<std::optional<CalibIdentification>, 2> ids;
  CalibIdentifyOptions options = plan.identify;
  options.should_stop = [this] { return cancel_.load(std::memory_order_acquire); };
  for (const CalibAxisPlan& a : plan.axes) {
    {
      const std::lock_guard lock(mu_);
      axis_ = a.axis;
      stage_ = "identify";
    }
    const auto i = static_cast<std::size_t>(a.axis);
    auto id = calib_identify(a.sequence, sensor[i], options);
    if (cancel_.load(std::memory_order_acquire) || (id && id->cancelled)) {
      return finish(CalibState::kCancelled);
    }
    if (!id)
      return finish(CalibState::kFailed, std::string(kAxisNames[i]) + ": " + id.error().message());
    ids[i] = id.value();
    const std::lock_guard lock(mu_);
    result_[kAxisNames[i]] = calib_axis_json(*ids[i]);
    ++identified_;
  }
  {
    const std::lock_guard lock(mu_);
    stage_ = "save";
  }
  const auto profile =
      calib_profile(plan.base, {ids[0] ? &*ids[0] : nullptr, ids[1] ? &*ids[1] : nullptr},
                    "identified by calibrate.run from the position sensor");
  if (!profile) return finish(CalibState::kFailed, profile.error().message());
  auto saved = save(plan.profile, profile.value(), cancel_);
  if (cancel_.load(std::memory_order_acquire)) return finish(CalibState::kCancelled);
  if (!saved) return finish(CalibState::kFailed, saved.error().message());
  finish(CalibState::kDone);
}

double CalibJob::progress_locked() const {
  if (state_ == CalibState::kDone) return 1.0;
  if (samples_ == 0) return 0.0;
  std::size_t played = played_before_;
  if (playing_) played += playing_->played.load(std::memory_order_relaxed);
  const double play = std::min(1.0, static_cast<double>(played) / static_cast<double>(samples_));
  const double fit = axes_ > 0 ? static_cast<double>(identified_) / axes_ : 0.0;
  return kPlayShare * play + (1.0 - kPlayShare) * fit;
}

json CalibJob::status() const {
  const std::lock_guard lock(mu_);
  const bool over = state_ != CalibState::kRunning && state_ != CalibState::kIdentifying;
  const auto end = over ? ended_ : std::chrono::steady_clock::now();
  const double elapsed =
      state_ == CalibState::kIdle ? 0.0 : std::chrono::duration<double>(end - started_).count();
  json result = result_;
  if (state_ == CalibState::kDone) result["profile"] = profile_;
  return {{"state", calib_state_name(state_)},
          {"profile", state_ == CalibState::kIdle ? json(nullptr) : json(profile_)},
          {"axis", axis_ < 0 ? json(nullptr) : json(kAxisNames[axis_])},
          {"stage", state_ == CalibState::kIdle ? json(nullptr) : json(stage_)},
          {"progress", progress_locked()},
          {"elapsed_s", elapsed},
          {"duration_s", duration_s_},
          {"error", error_.empty() ? json(nullptr) : json(error_)},
          {"result", state_ == CalibState::kIdle ? json(nullptr) : result}};
}

json CalibJob::brief() const {
  const std::lock_guard lock(mu_);
  return {{"state", calib_state_name(state_)}, {"progress", progress_locked()}};
}

}  // namespace spmscan::api
