#pragma once
// Order statistics shared by the image, viz, match and evaluation code.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace sss {

// Value at percentile p (0..100) of `values` (taken by value and partially sorted); 0 when empty.
template <class T>
double Percentile(std::vector<T> values, double p) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(p / 100.0 * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return static_cast<double>(values[k]);
}

template <class T>
double Median(std::vector<T> values) {
  return Percentile(std::move(values), 50.0);
}

template <class T>
double Mean(const std::vector<T>& values) {
  double sum = 0.0;
  for (const T& v : values) sum += static_cast<double>(v);
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

// A robust location and scale: the median and the interquartile range scaled to a Gaussian's
// standard deviation (IQR / 1.349), floored at `min_spread`.
struct RobustLevels {
  double median = 0.0;
  double spread = 0.0;
};

// The ranks of the 25th, 50th and 75th percentiles among n values (Percentile's ranks).
inline std::vector<size_t> QuartileRanks(size_t n) {
  const auto rank = [&](double p) {
    return std::min(n - 1, static_cast<size_t>(p / 100.0 * static_cast<double>(n - 1)));
  };
  return {rank(25.0), rank(50.0), rank(75.0)};
}

// The values at `ranks` (0 = smallest) of `values`, exactly the ones std::nth_element would put
// there, by a radix selection: a histogram of an order-preserving key over its range (about one
// bucket per 4 values), then std::nth_element over the few values of each selected bucket (no
// copy of all of them; for the robust levels of a canonical image, 2.5 million values, faster
// than three std::nth_element on a copy, measured 5-8x; for the medians of canonical columns of
// ~2000 values, 2.1x). Ranks beyond the end give the largest; empty values, none.
std::vector<float> OrderStatistics(const std::vector<float>& values, const std::vector<size_t>& ranks);

template <class T>
RobustLevels RobustLevelsOf(const std::vector<T>& values, double min_spread = 1e-6) {
  RobustLevels out;
  if (values.empty()) {
    out.spread = min_spread;
    return out;
  }
  // One copy, three selections: after the median's, the quartiles lie in the halves on either
  // side of it, so each is selected there, exactly.
  std::vector<T> v = values;
  const std::vector<size_t> k = QuartileRanks(v.size());
  const auto at = [&](size_t r) { return v.begin() + static_cast<long>(r); };
  std::nth_element(v.begin(), at(k[1]), v.end());
  out.median = static_cast<double>(v[k[1]]);
  std::nth_element(v.begin(), at(k[0]), at(k[1]));
  const double q25 = static_cast<double>(v[k[0]]);
  if (k[2] > k[1]) std::nth_element(at(k[1] + 1), at(k[2]), v.end());
  const double q75 = static_cast<double>(v[k[2]]);
  out.spread = std::max((q75 - q25) / 1.349, min_spread);
  return out;
}

// Floats by OrderStatistics (the same values).
template <>
RobustLevels RobustLevelsOf<float>(const std::vector<float>& values, double min_spread);

}  // namespace sss
