#include "sss/eval/error_stats.h"

#include <algorithm>
#include <cmath>

namespace sss::eval {

ErrorStats SummarizeErrors(std::vector<double> errors) {
  ErrorStats s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  s.mean = sum / s.count;
  s.rmse = std::sqrt(sum_sq / s.count);
  std::sort(errors.begin(), errors.end());
  const size_t n = errors.size();
  s.median = n % 2 == 1 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  return s;
}

}  // namespace sss::eval
