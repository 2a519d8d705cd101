#pragma once
// benchmarks/bench_stats.hpp — order statistics of repeated timings, as JSON.
//
//   Samples ms;  for (...) ms.add(solution.solve_ms);
//   json["cold_ms"] = ms.json();   // {"median":..,"min":..,"max":..,"p99":..,"count":..}
//
// Medians and ranges, never means: the machines are shared and noisy.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <vector>

namespace bench {

/// Keys in the order written: nlohmann::json would sort them.
using Json = nlohmann::ordered_json;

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
  Json json() const {
    return {{"median", median()},
            {"min", min()},
            {"max", max()},
            {"p99", quantile(0.99)},
            {"count", values_.size()}};
  }

 private:
  std::vector<double> values_;
};

}  // namespace bench

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

namespace bench {

/// One command-line option of a benchmark: `--name VALUE` into an int or a double, or a flag.
struct Option {
  const char* name;
  int* integer = nullptr;
  double* number = nullptr;
  bool* flag = nullptr;  ///< set to `flag_value` when present
  bool flag_value = true;
};

/// Parses the options plus `--out FILE.json`; prints the usage and returns false on anything else.
inline bool parse(int argc, char** argv, std::initializer_list<Option> options, std::string& out) {
  for (int i = 1; i < argc; ++i) {
    bool known = false;
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
      known = true;
    }
    for (const Option& o : options) {
      if (known || std::strcmp(argv[i], o.name) != 0) continue;
      if (o.flag) {
        *o.flag = o.flag_value;
        known = true;
      } else if (i + 1 < argc) {
        if (o.integer) *o.integer = std::atoi(argv[++i]);
        if (o.number) *o.number = std::atof(argv[++i]);
        known = true;
      }
    }
    if (!known) {
      std::fprintf(stderr, "usage: %s", argv[0]);
      for (const Option& o : options) std::fprintf(stderr, o.flag ? " [%s]" : " [%s N]", o.name);
      std::fprintf(stderr, " [--out FILE.json]\n");
      return false;
    }
  }
  return true;
}

/// Writes the result to `out`, or to stdout when no file was given.
inline void emit(const Json& root, const std::string& out) {
  if (out.empty()) std::cout << root.dump(2) << "\n";
  else std::ofstream(out) << root.dump(2) << "\n";
}

}  // namespace bench
