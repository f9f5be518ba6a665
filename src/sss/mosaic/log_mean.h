#pragma once
// The mean log of positive values, for mosaics' overviews and consistency layers (internal to
// sss/mosaic).

#include <cmath>

namespace sss::mosaic {

// The mean log of positive values, as the log of their product (one log per mean instead of one
// per value), renormalised before a double could overflow or underflow: a float factor is within
// [1e-45, 3e38], so the product stays within [1e-195, 1e189].
class LogMean {
 public:
  void Add(float v) {  // values that are not finite and > 0 are skipped
    if (!(std::isfinite(v) && v > 0.0f)) return;
    product_ *= v;
    ++n_;
    if (product_ < 1e-150 || product_ > 1e150) log_sum_ += std::log(product_), product_ = 1.0;
  }
  int count() const { return n_; }
  double Mean() const { return (log_sum_ + std::log(product_)) / n_; }  // count() > 0

 private:
  double log_sum_ = 0.0, product_ = 1.0;
  int n_ = 0;
};

}  // namespace sss::mosaic
