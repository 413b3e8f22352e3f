// Small helpers shared by the C++ unit tests.
#pragma once

#include <omp.h>

#include <Eigen/Core>

namespace test {

/// Sets the OpenMP thread count for a test and restores it on exit.
class Threads {
 public:
  explicit Threads(int n) : old_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~Threads() { omp_set_num_threads(old_); }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;

 private:
  int old_;
};

/// exp(A) by its Taylor series (|A| ~ 1 in the tests: 40 terms reach round-off).
inline Eigen::Matrix3d expm(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Identity(), term = Eigen::Matrix3d::Identity();
  for (int k = 1; k <= 40; ++k) {
    term = term * a / k;
    sum += term;
  }
  return sum;
}

}  // namespace test
