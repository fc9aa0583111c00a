// relay_bank.hpp: a bank of non-ideal relays (discrete hysterons) — O(relays) per sample.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "model/result.hpp"

namespace spmscan {

/// Discrete non-ideal relays (Неидеальное Реле): relay i switches to +1 when the input reaches
/// its up threshold α_i, to −1 when it falls to its down threshold β_i ≤ α_i, and holds in
/// between; the bank outputs Σ w_i·s_i (a jump of 2·w_i per switch). Empty: no bank. Field
/// names in errors are "relays.up_V[1]", "relays.down_V[0]", "relays.weights_nm[2]", …
struct RelayConfig {
  std::vector<double> up_V;        ///< α_i, within ±v_sat_V
  std::vector<double> down_V;      ///< β_i, −v_sat_V … α_i (β = α: an ideal relay)
  std::vector<double> weights_nm;  ///< w_i ≥ 0, half the jump of relay i, nm; ≤ 1e9
};

/// Most relays one bank may hold (per-sample work is linear in them).
inline constexpr std::size_t kMaxRelays = 4096;

/// Checks every field against the drive range ±v_sat_V; errors name it as prefix + field.
Result<RelayConfig> validate(const RelayConfig& c, double v_sat_V, const std::string& prefix = {});

/// The relays of a RelayConfig with their states. A relay is exact at its thresholds: the
/// sample whose input reaches α (v ≥ α) switches it up, the one that reaches β (v ≤ β) down;
/// an ideal relay (β = α) sits up at v = α. All memory is allocated in make(); step() never
/// allocates or throws.
class RelayBank {
 public:
  /// Validates the configuration (thresholds within ±v_sat_V) and builds it after reset(−1).
  static Result<RelayBank> make(const RelayConfig& c, double v_sat_V);

  /// The state after driving to −v_sat_V (at = −1: all down), to +v_sat_V (at = +1: all up),
  /// or demagnetized at 0 V (at = 0: the limit of an alternation of decaying amplitude, up
  /// where α + β < 0 and down where α + β > 0, then switched as the input 0 V switches it).
  void reset(int at = -1);

  /// Advances to input v (volts) and returns the output (nm). A non-finite v holds the input.
  double step(double v) noexcept;

  double output() const { return y_; }                ///< the output of the last step, nm
  double input() const { return v_; }                 ///< the last finite input, V
  std::size_t size() const { return s_.size(); }      ///< relays in the bank
  int state(std::size_t i) const { return s_[i]; }    ///< +1 (up) or −1 (down) of relay i
  const RelayConfig& config() const { return cfg_; }  ///< the configuration as given

 private:
  RelayBank() = default;
  void sum();

  RelayConfig cfg_{};
  std::vector<int> s_;  // relay states, ±1
  double vsat_ = 0, v_ = 0, y_ = 0;
};

}  // namespace spmscan
