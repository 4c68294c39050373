// Grid construction, location and the cell-average split.
#include <gtest/gtest.h>

#include "pbm/grid.hpp"

using namespace hsgsim::pbm;

TEST(Axis, GeometricEdgesAndPivots) {
  const Axis a = Axis::geometric(1e-12, 2.0, 10);
  ASSERT_EQ(a.size(), 10);
  EXPECT_DOUBLE_EQ(a.edge(0), 1e-12);
  EXPECT_DOUBLE_EQ(a.edge(10), 1e-12 * 1024);
  EXPECT_DOUBLE_EQ(a.pivot(0), 1.5e-12);
  for (int i = 0; i + 1 < a.size(); ++i) EXPECT_NEAR(a.pivot(i + 1) / a.pivot(i), 2.0, 1e-14);
  EXPECT_DOUBLE_EQ(a.virtual_pivot(), 2.0 * a.pivot(9));
}

TEST(Axis, FromZeroHasADrySection) {
  const Axis a = Axis::geometric(1e-14, 2.0, 5, true);
  ASSERT_EQ(a.size(), 5);
  EXPECT_EQ(a.edge(0), 0.0);
  EXPECT_EQ(a.pivot(0), 0.0);
  EXPECT_DOUBLE_EQ(a.edge(1), 1e-14);
  EXPECT_DOUBLE_EQ(a.pivot(1), 1.5e-14);
  EXPECT_EQ(a.locate(0.0), 0);
  EXPECT_EQ(a.locate(0.5e-14), 0);
  EXPECT_EQ(a.locate(1e-14), 1);
  EXPECT_EQ(a.locate(a.edge(5)), 5);  // beyond the grid
}

TEST(Axis, RejectsBadParameters) {
  EXPECT_THROW(Axis::geometric(-1.0, 2.0, 4), std::invalid_argument);
  EXPECT_THROW(Axis::geometric(1.0, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(Axis::geometric(1.0, 2.0, 0), std::invalid_argument);
  EXPECT_THROW(Axis::geometric(1e-300, 10.0, 4000), std::invalid_argument);  // overflow
}

TEST(Split, KeepsNumberAndBothMasses) {
  const Grid g(Axis::geometric(1e-12, 2.0, 8), Axis::geometric(1e-13, 2.0, 6, true));
  for (double x : {1.6e-12, 2.1e-12, 7.7e-12, 1.1e-10}) {
    for (double y : {0.0, 3e-14, 1.9e-13, 2.2e-12}) {
      const int i = g.solid().locate(x), j = g.liquid().locate(y);
      ASSERT_LT(i, g.ns());
      ASSERT_LT(j, g.nl());
      const Split s = cell_average_split(g, i, j, x, y);
      double n = 0, mx = 0, my = 0;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const double w = s.wi[a] * s.wj[b];
          EXPECT_GE(w, 0.0);
          const double xp = s.i[a] < g.ns() ? g.solid().pivot(s.i[a]) : g.solid().virtual_pivot();
          const double yp = s.j[b] < g.nl() ? g.liquid().pivot(s.j[b]) : g.liquid().virtual_pivot();
          n += w;
          mx += w * xp;
          my += w * yp;
        }
      EXPECT_NEAR(n, 1.0, 1e-15);
      EXPECT_NEAR(mx / x, 1.0, 1e-14);
      if (y > 0) EXPECT_NEAR(my / y, 1.0, 1e-14); else EXPECT_EQ(my, 0.0);
    }
  }
}

TEST(Split, BelowTheFirstPivotKeepsMass) {
  const Grid g(Axis::geometric(1e-12, 2.0, 8), Axis::none());
  const Split s = cell_average_split(g, 0, 0, 1.2e-12, 0.0);
  EXPECT_EQ(s.i[0], 0);
  EXPECT_NEAR(s.wi[0] * g.solid().pivot(0), 1.2e-12, 1e-26);
}
