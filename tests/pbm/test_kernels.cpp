// Kernel shapes against their formulas, and the name table.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "pbm/kernels/kernel.hpp"

using namespace hsgsim::pbm;

TEST(Kernels, ShapesMatchTheirFormulas) {
  const KernelParams p{1500.0, 1000.0, 0.0};
  EXPECT_EQ(make_kernel("constant", p)->shape(1, 2, 3, 4), 1.0);
  EXPECT_EQ(make_kernel("sum", p)->shape(1, 2, 3, 4), 10.0);
  EXPECT_EQ(make_kernel("product", p)->shape(1, 2, 3, 4), 21.0);
  // EKE: two granules of 100 um and 200 um diameter (liquid-free, rho_s = 1500)
  const double l1 = 100e-6, l2 = 200e-6;
  const double m1 = 1500.0 * std::numbers::pi / 6 * l1 * l1 * l1, m2 = 1500.0 * std::numbers::pi / 6 * l2 * l2 * l2;
  const double expect = (l1 + l2) * (l1 + l2) * std::sqrt(1 / (l1 * l1 * l1) + 1 / (l2 * l2 * l2));
  EXPECT_NEAR(make_kernel("eke", p)->shape(m1, 0, m2, 0) / expect, 1.0, 1e-12);
}

TEST(Kernels, EkeIsHomogeneousOfDegreeOneSixthInVolume) {
  const auto k = make_kernel("eke", KernelParams{});
  const double a = k->shape(1e-10, 2e-11, 3e-9, 0.0);
  const double b = k->shape(64e-10, 64 * 2e-11, 64 * 3e-9, 0.0);  // volume x 64 -> l x 4
  EXPECT_NEAR(b / a, std::pow(64.0, 1.0 / 6.0), 1e-12);
}

TEST(Kernels, DiameterUsesBothPhasesAndPorosity) {
  const KernelParams p{1500.0, 1000.0, 0.2};
  const double v = (1e-9 / 1500.0 + 5e-10 / 1000.0) / 0.8;
  EXPECT_NEAR(granule_diameter(1e-9, 5e-10, p), std::cbrt(6 * v / std::numbers::pi), 1e-18);
}

TEST(Kernels, UnknownNameListsTheChoices) {
  try {
    (void)make_kernel("tan", KernelParams{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("constant, sum, product, eke"), std::string::npos) << e.what();
  }
}
