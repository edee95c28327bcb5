// Neumaier's compensated summation: the error of the sum stays ~2u |S| instead of growing with the
// number of terms, so a bound on rounding can be stated without a factor of the term count.
#pragma once

#include <cmath>

namespace nvs::plate {

class CompensatedSum {
 public:
  void add(double value) {
    const double t = sum_ + value;
    compensation_ += std::abs(sum_) >= std::abs(value) ? (sum_ - t) + value : (value - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

}  // namespace nvs::plate
