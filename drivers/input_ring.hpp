// input_ring.hpp: a driver's pending input rows (one per output sample, tagged with its index),
// filled and drained on the RT thread without allocating.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "drivers/driver.hpp"

namespace spmscan {

/// A ring of rows {sample index, `inputs` values}. Sized outside the RT thread
/// (configure); push() and drain() never allocate. push() and drain() run on one thread (the
/// engine's RT thread calls write() and then read_inputs()). When the reader falls behind, the
/// oldest rows are overwritten and counted in dropped().
class InputRing {
 public:
  /// Room for `rows` rows of `inputs` values each (non-RT).
  void configure(std::size_t rows, std::size_t inputs) {
    inputs_ = std::min<std::size_t>(inputs, kMaxInputs);
    sample_.assign(std::max<std::size_t>(rows, 1), 0);
    values_.assign(sample_.size() * inputs_, 0.0);
    clear();
  }
  /// Forgets every pending row.
  void clear() noexcept { head_ = size_ = dropped_ = 0; }
  /// Appends a row; values holds at least inputs() values.
  void push(std::uint64_t sample, const double* values) noexcept {
    if (size_ == sample_.size()) {  // the oldest row is lost
      head_ = (head_ + 1) % sample_.size();
      --size_;
      ++dropped_;
    }
    const std::size_t r = (head_ + size_) % sample_.size();
    sample_[r] = sample;
    std::copy_n(values, inputs_, values_.begin() + r * inputs_);
    ++size_;
  }
  /// Moves the oldest rows into `into` (as many as fit); returns the rows moved.
  std::size_t drain(const InputRows& into) noexcept {
    std::size_t n = std::min(size_, into.sample.size());
    if (inputs_ > 0) n = std::min(n, into.values.size() / inputs_);
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t k = (head_ + r) % sample_.size();
      into.sample[r] = sample_[k];
      std::copy_n(values_.begin() + k * inputs_, inputs_, into.values.begin() + r * inputs_);
    }
    head_ = (head_ + n) % sample_.size();
    size_ -= n;
    return n;
  }
  std::size_t size() const noexcept { return size_; }          ///< rows pending
  std::size_t inputs() const noexcept { return inputs_; }      ///< values per row
  std::uint64_t dropped() const noexcept { return dropped_; }  ///< rows overwritten unread

 private:
  std::vector<std::uint64_t> sample_;
  std::vector<double> values_;  // row-major, inputs_ per row
  std::size_t inputs_ = 0, head_ = 0, size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace spmscan
