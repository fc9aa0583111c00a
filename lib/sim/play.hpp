// play.hpp: a Prandtl–Ishlinskii bank of play (backlash) operators — O(operators) per sample.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "model/result.hpp"

namespace spmscan {

/// A Prandtl–Ishlinskii stage: play operators F_r with dead-band half-widths r_i (ascending)
/// and weights w_i, output Σ w_i·F_{r_i}[v]. A weight may be negative (a play subtracted from
/// an earlier one saturates the pair: the whiskers of a backlash with gain) as long as the
/// weights up to every threshold sum to ≥ 0, so that no branch descends. Empty: no stage.
/// Field names in errors are "play.thresholds_V[2]", "play.weights_nm_per_V[0]", …
struct PlayConfig {
  std::vector<double> thresholds_V;      ///< r_i, 0 … v_sat_V, ascending; r = 0 is linear
  std::vector<double> weights_nm_per_V;  ///< w_i, nm per volt of play output; ±1e6
};

/// Most operators one bank may hold (per-sample work is linear in them).
inline constexpr std::size_t kMaxPlayOperators = 4096;

/// Checks every field against the drive range ±v_sat_V; errors name it as prefix + field.
Result<PlayConfig> validate(const PlayConfig& c, double v_sat_V, const std::string& prefix = {});

/// The classical play (backlash) operator: its output z follows the input v with a dead band,
/// z ← max(v − r, min(v + r, z)), so it is rate-independent and exact at every reversal; a
/// bank of them is the Prandtl–Ishlinskii model, whose branches obey Masing's rule
/// y = y_turn ± 2φ(|v − v_turn| / 2) with the initial loading curve φ(v) = Σ w_i·(v − r_i)₊.
/// All memory is allocated in make(); step() never allocates or throws.
class PlayBank {
 public:
  /// Validates the configuration (thresholds within ±v_sat_V) and builds it after reset(−1).
  static Result<PlayBank> make(const PlayConfig& c, double v_sat_V);

  /// The state after driving to −v_sat_V (at = −1), to +v_sat_V (at = +1), or demagnetized
  /// at 0 V (at = 0: every z = 0, the limit of an alternation of decaying amplitude).
  void reset(int at = -1);

  /// Advances to input v (volts) and returns the output (nm). A non-finite v holds the input.
  double step(double v) noexcept;

  double output() const { return y_; }                       ///< the output of the last step, nm
  double input() const { return v_; }                        ///< the last finite input, V
  std::size_t size() const { return z_.size(); }             ///< operators in the bank
  double play_output(std::size_t i) const { return z_[i]; }  ///< z of operator i, V
  const PlayConfig& config() const { return cfg_; }          ///< the configuration as given

 private:
  PlayBank() = default;
  void sum();

  PlayConfig cfg_{};
  std::vector<double> z_;  // operator outputs, V
  double vsat_ = 0, v_ = 0, y_ = 0;
};

}  // namespace spmscan
