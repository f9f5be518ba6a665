#pragma once
// Summary statistics of a set of non-negative errors (distances, m), shared by the metrics.

#include <vector>

namespace sss::eval {

struct ErrorStats {
  int count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;  // the middle value; the mean of the two middle values for an even count
  double max = 0.0;
};

// All zeros when `errors` is empty.
ErrorStats SummarizeErrors(std::vector<double> errors);

}  // namespace sss::eval
