// Tests of convergence.h.
#include "dlap/support/convergence.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(FittedRate, RecoversAPowerLawAndRejectsDegenerateInput) {
  const std::vector<double> h{0.1, 0.05, 0.025, 0.0125};
  std::vector<double> err;
  for (double x : h) err.push_back(3.0 * std::pow(x, 0.75));
  EXPECT_NEAR(dlap::fitted_rate(h, err), 0.75, 1e-12);
  EXPECT_TRUE(std::isnan(dlap::fitted_rate({0.1}, {1.0})));
  EXPECT_TRUE(std::isnan(dlap::fitted_rate({0.1, 0.1}, {1.0, 2.0})));
}
