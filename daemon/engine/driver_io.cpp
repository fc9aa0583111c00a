// driver_io.cpp: fault events, inputs, sensor and true position read each period; read-back.
#include "engine/driver_io.hpp"

#include <algorithm>

namespace spmscan::engine {

DriverIo::DriverIo(const DriverInfo& info, std::size_t rows)
    : inputs_(std::min<std::size_t>(info.inputs.size(), kMaxInputs)),
      sample_(inputs_ > 0 ? std::max<std::size_t>(rows, 1) : 0),
      values_(sample_.size() * inputs_) {
  const auto in_range = [this](int k) { return k >= 0 && static_cast<std::size_t>(k) < inputs_; };
  if (info.has_position_sensor && in_range(info.sensor_input_x) && in_range(info.sensor_input_y)) {
    sensor_x_ = info.sensor_input_x;
    sensor_y_ = info.sensor_input_y;
  }
}

void DriverIo::poll(Driver& d, Renderer& r, Status& st) noexcept {
  DriverFault f;
  while (d.poll_fault(&f)) {
    if (st.driver_fault == DriverFaultKind::kNone) {
      st.driver_fault = f.kind;
      st.driver_fault_sample = f.sample;
    }
    unreachable_ = static_cast<ChannelMask>(unreachable_ | (kAllChannels & ~f.reachable));
    r.fault(Fault::kDriverFault);
  }
  if (st.state != State::kFault && unreachable_ == 0) {  // reset: the event is history
    st.driver_fault = DriverFaultKind::kNone;
    st.driver_fault_sample = 0;
  }
  st.unreachable_channels = unreachable_;
  if (unreachable_ != 0) st.parked = false;

  st.input_count = static_cast<std::uint8_t>(inputs_);
  if (inputs_ > 0) {
    const std::size_t n = d.read_inputs({sample_, values_});
    if (n > 0) {
      st.input_rows += n;
      st.input_sample = sample_[n - 1];
      std::copy_n(values_.begin() + (n - 1) * inputs_, inputs_, st.inputs.begin());
      if (sensor_x_ >= 0)
        r.sensor_rows({sample_.data(), n}, {values_.data(), n * inputs_}, inputs_, sensor_x_,
                      sensor_y_);
    }
  }
  st.has_position_sensor = d.sensor_position(&st.sensor_x_nm, &st.sensor_y_nm);
  st.has_true_position = d.true_position(&st.true_x_nm, &st.true_y_nm);
}

std::optional<std::array<double, kChannels>> DriverIo::read_back(Driver& d,
                                                                 const DriverInfo& info) {
  std::array<double, kChannels> v{};
  if (!info.can_read_back || !d.read_back(&v)) return std::nullopt;
  return v;
}

}  // namespace spmscan::engine
