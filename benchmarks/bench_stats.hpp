#pragma once
// benchmarks/bench_stats.hpp — order statistics of repeated timings, as JSON.
//
//   Samples ms;  for (...) ms.add(solution.solve_ms);
//   json.object("cold_ms", ms.json());   // {"median":..,"min":..,"max":..,"p99":..,"count":..}
//
// Medians and ranges, never means: the machines are shared and noisy.

#include <algorithm>
#include <vector>

#include "../examples/common/json.hpp"

namespace bench {

class Samples {
 public:
  void add(double v) { values_.push_back(v); }
  bool empty() const { return values_.empty(); }
  double quantile(double q) const {
    if (values_.empty()) return 0.0;
    std::vector<double> v = values_;
    std::sort(v.begin(), v.end());
    const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
  }
  double median() const { return quantile(0.5); }
  double min() const { return quantile(0.0); }
  double max() const { return quantile(1.0); }
  examples::JsonObject json() const {
    examples::JsonObject o;
    o.number("median", median()).number("min", min()).number("max", max()).number("p99", quantile(0.99));
    o.integer("count", static_cast<long long>(values_.size()));
    return o;
  }

 private:
  std::vector<double> values_;
};

}  // namespace bench
