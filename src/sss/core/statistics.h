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

template <class T>
RobustLevels RobustLevelsOf(const std::vector<T>& values, double min_spread = 1e-6) {
  RobustLevels out;
  if (values.empty()) {
    out.spread = min_spread;
    return out;
  }
  // One copy, three selections (Percentile's ranks): after the median's, the quartiles lie in
  // the halves on either side of it, so each is selected there, exactly.
  std::vector<T> v = values;
  const auto rank = [&](double p) {
    return std::min(v.size() - 1, static_cast<size_t>(p / 100.0 * static_cast<double>(v.size() - 1)));
  };
  const size_t k25 = rank(25.0), k50 = rank(50.0), k75 = rank(75.0);
  const auto at = [&](size_t k) { return v.begin() + static_cast<long>(k); };
  std::nth_element(v.begin(), at(k50), v.end());
  out.median = static_cast<double>(v[k50]);
  std::nth_element(v.begin(), at(k25), at(k50));
  const double q25 = static_cast<double>(v[k25]);
  if (k75 > k50) std::nth_element(at(k50 + 1), at(k75), v.end());
  const double q75 = static_cast<double>(v[k75]);
  out.spread = std::max((q75 - q25) / 1.349, min_spread);
  return out;
}

}  // namespace sss
