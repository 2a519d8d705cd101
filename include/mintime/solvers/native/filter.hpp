#pragma once
// mintime/solvers/native/filter.hpp — the line search's filter: pairs (θ, φ) that a trial
// point must not be dominated by (Fletcher & Leyffer; Wächter & Biegler 2006, §2.3).
//
//   ipm::Filter filter;
//   if (filter.acceptable(theta_trial, phi_trial)) { /* ... */ }
//   filter.add((1 - γ_θ) θ, φ - γ_φ θ);     // margins are the caller's (the line search's)
//   filter.reset();                        // a new barrier problem: a new filter
//
// A fixed capacity, so that it is a plain value: no allocation, and saving it with the
// iterate is one assignment.

#include <algorithm>
#include <array>

#include "algorithm_parameters.hpp"

namespace mintime::ipm {

class Filter {
 public:
  static constexpr int capacity = AlgorithmParameters::filter_capacity;
  struct Entry {
    double theta = 0.0, phi = 0.0;
  };

  /// False if some entry has both θ_k <= theta and φ_k <= phi.
  bool acceptable(double theta, double phi) const {
    for (int k = 0; k < size_; ++k)
      if (theta >= entries_[at(k)].theta && phi >= entries_[at(k)].phi) return false;
    return true;
  }

  /// Drops the entries the new one dominates, then appends it; when full, the oldest goes.
  void add(double theta, double phi) {
    int kept = 0;
    for (int k = 0; k < size_; ++k)
      if (!(entries_[at(k)].theta >= theta && entries_[at(k)].phi >= phi))
        entries_[at(kept++)] = entries_[at(k)];
    size_ = kept;
    if (size_ == capacity) {
      std::rotate(entries_.begin(), entries_.begin() + 1, entries_.end());
      --size_;
    }
    entries_[at(size_++)] = {theta, phi};
  }

  void reset() { size_ = 0; }
  int size() const { return size_; }
  /// Entry k, oldest first.
  const Entry& operator[](int k) const { return entries_[at(k)]; }

 private:
  static std::size_t at(int k) { return static_cast<std::size_t>(k); }
  std::array<Entry, capacity> entries_{};
  int size_ = 0;
};

}  // namespace mintime::ipm
