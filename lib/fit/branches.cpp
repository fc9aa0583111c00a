// branches.cpp: reversals of a noisy signal by a zigzag with a hysteresis threshold.
#include "fit/branches.hpp"

#include <algorithm>
#include <cmath>

namespace spmscan {
namespace {

struct Turns {
  std::vector<std::size_t> index;
  std::vector<std::int8_t> kind;
};

// Index of the extremum of s on [from, to] (the first one on ties): the largest if kind > 0.
std::size_t extremum(std::span<const double> s, std::size_t from, std::size_t to, int kind) {
  std::size_t best = from;
  for (std::size_t i = from + 1; i <= to; ++i) {
    if (kind > 0 ? s[i] > s[best] : s[i] < s[best]) best = i;
  }
  return best;
}

// Zigzag: a maximum is confirmed once s has fallen more than h below it (and had risen more
// than h up to it), a minimum likewise; confirmed turns alternate by construction.
Turns zigzag(std::span<const double> s, double h) {
  Turns t;
  const std::size_t n = s.size();
  if (n < 2) return t;
  int state = 0;  // 0 undecided, +1 rising (tracking a maximum), −1 falling (tracking a minimum)
  std::size_t imax = 0, imin = 0;
  double low_before_max = s[0], high_before_min = s[0];  // prefix extremes when imax/imin were set
  for (std::size_t i = 1; i < n; ++i) {
    if (state == 0) {
      if (s[i] > s[imax]) {
        imax = i;
        low_before_max = s[imin];
      }
      if (s[i] < s[imin]) {
        imin = i;
        high_before_min = s[imax];
      }
      if (s[imax] - s[i] > h) {  // the first confirmed run falls
        if (s[imax] - low_before_max > h) {
          t.index.push_back(imax);
          t.kind.push_back(+1);
        }
        state = -1;
        imin = extremum(s, imax, i, -1);
      } else if (s[i] - s[imin] > h) {  // the first confirmed run rises
        if (high_before_min - s[imin] > h) {
          t.index.push_back(imin);
          t.kind.push_back(-1);
        }
        state = +1;
        imax = extremum(s, imin, i, +1);
      }
    } else if (state < 0) {
      if (s[i] < s[imin]) {
        imin = i;
      } else if (s[i] - s[imin] > h) {
        t.index.push_back(imin);
        t.kind.push_back(-1);
        state = +1;
        imax = extremum(s, imin, i, +1);
      }
    } else {
      if (s[i] > s[imax]) {
        imax = i;
      } else if (s[imax] - s[i] > h) {
        t.index.push_back(imax);
        t.kind.push_back(+1);
        state = -1;
        imin = extremum(s, imax, i, -1);
      }
    }
  }
  return t;
}

}  // namespace

std::vector<double> moving_average(std::span<const double> v, std::size_t width) {
  const std::size_t n = v.size();
  std::vector<double> out(v.begin(), v.end());
  const std::size_t half = width / 2;
  if (half == 0 || n < 3) return out;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    prefix[i + 1] = prefix[i] + v[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = std::min({half, i, n - 1 - i});  // symmetric window near the ends
    out[i] = (prefix[i + h + 1] - prefix[i - h]) / static_cast<double>(2 * h + 1);
  }
  return out;
}

Directions find_directions(std::span<const double> v, const ReversalOptions& opt) {
  Directions d;
  const std::size_t n = v.size();
  d.dir.assign(n, 1);
  d.smoothed.assign(v.begin(), v.end());
  if (n < 2) return d;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double h = opt.threshold * (*hi - *lo);

  Turns t = zigzag(v, h);
  if (!t.index.empty() && opt.smoothing > 0.0) {
    // Mean samples per half-cycle: from the spacing of the turns, or the turns cut the record.
    const double half_cycle =
        t.index.size() >= 2
            ? static_cast<double>(t.index.back() - t.index.front()) / (t.index.size() - 1)
            : static_cast<double>(n) / 2.0;
    const auto width = static_cast<std::size_t>(std::floor(opt.smoothing * half_cycle / 2.0));
    if (width > 0) {
      d.window = 2 * width + 1;
      d.smoothed = moving_average(v, d.window);
      t = zigzag(d.smoothed, h);
    }
  }
  d.turns = std::move(t.index);
  d.kinds = std::move(t.kind);
  if (d.turns.empty()) {
    const std::int8_t s = v.back() < v.front() ? -1 : 1;
    std::fill(d.dir.begin(), d.dir.end(), s);
    return d;
  }
  std::size_t k = 0;  // the next reversal at or after sample i
  for (std::size_t i = 0; i < n; ++i) {
    while (k < d.turns.size() && d.turns[k] < i)
      ++k;
    // A run ending in a maximum rises; after the last reversal the run opposes it.
    d.dir[i] = k < d.turns.size() ? d.kinds[k] : static_cast<std::int8_t>(-d.kinds.back());
  }
  // The ends of the record: a run cut short by the start (end) may have turned once more, by
  // less than the threshold — before the first maximum the signal rises from the least value
  // of the prefix, so the samples before that least value were falling. Taken when that partial
  // run spans more than a quarter of the threshold, so noise at the very ends does not count.
  const std::span<const double> s = d.smoothed;
  {
    const std::size_t first = d.turns.front();
    const std::size_t e = extremum(s, 0, first, -d.kinds.front());
    if (e > 0 && std::abs(s[e] - s[0]) > 0.25 * h) {
      std::fill(d.dir.begin(), d.dir.begin() + static_cast<std::ptrdiff_t>(e),
                static_cast<std::int8_t>(-d.kinds.front()));
    }
  }
  {
    const std::size_t last = d.turns.back();
    const std::size_t e = extremum(s, last, n - 1, -d.kinds.back());
    if (e < n - 1 && std::abs(s[e] - s[n - 1]) > 0.25 * h) {
      std::fill(d.dir.begin() + static_cast<std::ptrdiff_t>(e) + 1, d.dir.end(), d.kinds.back());
    }
  }
  return d;
}

}  // namespace spmscan
