// Project test helpers: Eigen comparisons with explicit tolerances.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace mbtrack::testing {

/// Asserts |a - b|_inf <= tol, printing both on failure.
template <typename A, typename B>
::testing::AssertionResult NearInf(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol << "\na = " << a.transpose()
                                       << "\nb = " << b.transpose();
}

}  // namespace mbtrack::testing
