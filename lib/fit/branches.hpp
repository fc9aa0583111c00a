// branches.hpp: direction of travel of a sampled signal — reversals by a hysteresis threshold.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace spmscan {

/// How reversals of a noisy signal are told from noise.
struct ReversalOptions {
  /// A turn counts only once the signal has come back from its running extremum by more than
  /// this fraction of its full range (max − min): noise and minor wiggles below it are ignored.
  double threshold = 0.1;
  /// Width of the centred moving average the extrema are located on, as a fraction of the mean
  /// number of samples per half-cycle (0 disables smoothing). It only moves where a reversal is
  /// placed; whether there is one is decided by the threshold.
  double smoothing = 0.02;
};

/// The direction of a signal at every sample, from its reversals.
struct Directions {
  std::vector<std::int8_t> dir;    ///< +1 rising, −1 falling, per sample
  std::vector<std::size_t> turns;  ///< sample index of each reversal (an extremum), increasing
  std::vector<std::int8_t> kinds;  ///< per reversal: +1 a maximum, −1 a minimum (alternating)
  std::vector<double> smoothed;    ///< the signal after the moving average the turns lie on
  std::size_t window = 1;          ///< width of that moving average, samples (1: none)
};

/// Reversals and per-sample direction of v, given in time order (the spacing in time does not
/// matter). A reversal is the extremum of the smoothed signal between two confirmed turns; the
/// sample at a reversal belongs to the run that ends there (a maximum is still rising). Samples
/// before the first and after the last reversal take the direction that run must have had —
/// unless the record cuts a further turn short: a partial run beyond the prefix's (suffix's)
/// extreme that spans more than a quarter of the threshold takes the other direction.
/// Without any reversal every sample gets the sign of v.back() − v.front() (+1 if equal).
/// Pure: v may hold any finite values; the caller checks size and finiteness.
Directions find_directions(std::span<const double> v, const ReversalOptions& opt = {});

/// Centred moving average of v over `width` samples (odd; shrinks symmetrically at the ends).
std::vector<double> moving_average(std::span<const double> v, std::size_t width);

}  // namespace spmscan
