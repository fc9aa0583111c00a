// preisach.hpp: a Preisach hysteresis operator — relays on a triangle grid, O(1) per sample.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/result.hpp"

namespace spmscan {

/// Parameters of the Preisach operator: relay hysterons with up threshold α and down threshold
/// β ≤ α on a grid over ±v_sat_V, weighted by a density factorized in coercivity hc = (α − β)/2
/// (lognormal) and interaction hi = (α + β)/2 (Gaussian), plus a reversible linear term. The
/// default shape was tuned to the 1995 Fig. 4(a) scanner: its major loop has H_y = 11.1 % and
/// lies within ⟨δ⟩ = 0.71 % (2020:90) of the published Leaf fit (a = 32.6 V, m = 3, n = 1).
struct PreisachConfig {
  double v_sat_V = 300.0;             ///< thresholds span ±v_sat_V; beyond, relays are saturated
  double y_sat_nm = 955.0;            ///< output at +v_sat_V after negative saturation
  double reversible_fraction = 0.75;  ///< share of y_sat_nm in the linear term; 0 … 0.99
  double coercive_V = 120.0;          ///< median coercivity hc of the relays; > 0
  double coercive_spread = 1.0;       ///< σ of ln hc (lognormal width); 0.05 … 3
  double interaction_V = 300.0;       ///< σ of the Gaussian interaction hi; > 0
  int levels = 200;                   ///< grid cells per threshold axis; 8 … 1024
  int max_turning_points = 256;  ///< memory depth before the smallest loop is merged; 4 … 4096
};

/// Checks every field; the error names it as prefix + field (e.g. "hysteresis.levels").
Result<PreisachConfig> validate(const PreisachConfig& c, const std::string& prefix = {});

/// The classical Preisach model with a density that is constant on each grid cell (half cells
/// on the diagonal), so its Everett function E(α, β) — the weight of the relays with
/// β ≤ β′ ≤ α′ ≤ α — is exact and O(1) from prefix sums for any real α, β. The state is the
/// staircase interface, stored as its alternating corner points (the dominant extrema of the
/// input) with prefix sums of their Everett terms: a sample costs O(1) plus O(1) amortized per
/// wiped-out loop, whatever the grid size. Wipe-out and congruency of minor loops hold
/// exactly, as in any Preisach model. A memory that is full (max_turning_points nested loops)
/// merges the neighbouring pair of turning points whose removal flips the least relay weight,
/// O(max_turning_points) on that sample; merge_error_nm() bounds the effect. All memory is
/// allocated in make(); step() never allocates or throws.
class Preisach {
 public:
  /// Validates the configuration and tabulates the weights.
  static Result<Preisach> make(const PreisachConfig& c);

  /// Forgets the history: the state after driving to −v_sat_V (at = −1), to +v_sat_V (at = +1),
  /// or through an alternation of decaying amplitude to 0 V (at = 0, demagnetized).
  void reset(int at = -1);

  /// Advances to input v (volts) and returns the output (nm). A non-finite v holds the input.
  double step(double v);

  double output() const { return y_; }  ///< the output of the last step, nm
  double input() const { return v_; }   ///< the last finite input, V
  /// Fraction of the relay weight switched up, 0 … 1 (1 at positive saturation).
  double up_weight() const { return up_; }
  /// Turning points held, the virtual bottom −v_sat_V included (1 after reset(−1)).
  int depth() const { return n_; }
  /// Times the memory was full and the loop of least weight was merged away.
  std::uint64_t merges() const { return merges_; }
  /// Bound on how far merging has moved the output from that of an unbounded memory, nm: each
  /// merge flips one rectangle of relays, and later sweeps can only shrink such differences.
  double merge_error_nm() const { return merge_error_; }

  /// Everett function E(α, β) for β ≤ α: relay weight in β ≤ β′ ≤ α′ ≤ α, normalized to 1 total.
  double everett(double alpha, double beta) const;
  /// Weight of grid cell (i, j), j ≤ i: relays with α in [node(i), node(i+1)], β in
  /// [node(j), node(j+1)] (a half cell for i = j); normalized to 1 over all cells.
  double cell_weight(int i, int j) const { return m_[idx(i, j)]; }
  double node(int i) const { return -vsat_ + h_ * i; }   ///< grid threshold i = 0 … levels, V
  int levels() const { return n_lev_; }                  ///< grid cells per axis
  const PreisachConfig& config() const { return cfg_; }  ///< the configuration as given

 private:
  Preisach() = default;
  std::size_t idx(int i, int j) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_lev_ + 1) +
           static_cast<std::size_t>(j);
  }
  double segment(double from, double to) const;  // ±E of the triangle a monotone run sweeps
  void push(double t);
  void merge_smallest();
  void rebuild_prefix(int from);

  PreisachConfig cfg_{};
  int n_lev_ = 0;
  double vsat_ = 0, h_ = 0, inv_h_ = 0;
  double rev_gain_ = 0, hyst_gain_ = 0;  // nm per V of the linear term; nm per unit of 2·up − 1
  // Tables over the grid, row-major (levels + 1 wide): cell weights m, row prefix sums
  // R(i, j) = Σ_{j′<j} m(i, j′), column prefix sums C(j, i) = Σ_{j≤i′<i} m(i′, j), and the
  // Everett function at nodes G(hi, lo) = E(node(hi), node(lo)). Immutable after make() and
  // shared, so that copying an operator (a probe, a snapshot) copies only its memory.
  struct Tables {
    std::vector<double> m, row, col, grid;
  };
  std::shared_ptr<const Tables> tables_;
  const double *m_ = nullptr, *row_ = nullptr, *col_ = nullptr, *grid_ = nullptr;
  // The interface: turning points t_[0 … n_) (t_[0] the virtual bottom), prefix sums
  // p_[k] = Σ_{i=1..k} segment(t_[i−1], t_[i]), the running input and its direction.
  std::vector<double> t_, p_;
  int n_ = 1, cap_ = 0;
  int dir_ = 1;
  double u_ = 0, v_ = 0, y_ = 0, up_ = 0, merge_error_ = 0;
  std::uint64_t merges_ = 0;
};

}  // namespace spmscan
