// Exchange between compartments: conservation and the closed-form two-compartment solution.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "pbm/integrator.hpp"
#include "pbm/mechanisms/aggregation.hpp"

using namespace hsgsim;
using namespace hsgsim::pbm;
using namespace hsgsim::pbm::test;

namespace {
compartments::Network two(double V1, double V2, double q12, double q21) {
  compartments::Network n;
  n.name = {"a", "b"};
  n.volume = {V1, V2};
  n.Q = {0.0, q12, q21, 0.0};
  return n;
}
}  // namespace

TEST(Exchange, TwoCompartmentsMatchTheClosedForm) {
  const double V1 = 1e-4, V2 = 4e-4, q = 2e-5;
  Model m(Grid(Axis::geometric(1e-12, 2.0, 6), Axis::none()), two(V1, V2, q, q));
  const Layout& L = m.layout();
  std::vector<double> y0(L.size(), 0.0);
  for (int c = 0; c < L.cells; ++c) {
    y0[L.n(c, 0)] = 1e12 * (c + 1);
    y0[L.n(c, 1)] = 1e11;
  }
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol.assign(L.size(), 1e-2);
  CvodeIntegrator cv(m, 0.0, y0, opt);
  const double t = 3.0;
  cv.advance(t);
  const auto y = cv.state();
  const double lambda = q * (1 / V1 + 1 / V2);
  for (int c = 0; c < L.cells; ++c) {
    const double total = V1 * y0[L.n(c, 0)] + V2 * y0[L.n(c, 1)];
    const double D = (y0[L.n(c, 0)] - y0[L.n(c, 1)]) * std::exp(-lambda * t);
    const double N2 = (total - V1 * D) / (V1 + V2), N1 = N2 + D;
    EXPECT_NEAR(y[L.n(c, 0)] / N1, 1.0, 1e-7) << c;
    EXPECT_NEAR(y[L.n(c, 1)] / N2, 1.0, 1e-7) << c;
    EXPECT_NEAR((V1 * y[L.n(c, 0)] + V2 * y[L.n(c, 1)]) / total, 1.0, 1e-12) << c;  // holdup kept
  }
}

TEST(Exchange, KeepsTheTotalNumberWithThreeCompartmentsInALoop) {
  compartments::Network n;
  n.volume = {1e-4, 5e-4, 2e-4};
  n.Q = {0, 3e-5, 0, 0, 0, 3e-5, 3e-5, 0, 0};  // a -> b -> c -> a
  PbmSpec s;
  s.solid = {1e-13, 2.0, 24};
  s.initial = {InitialShape::exponential, 1e12, 1e-11, 0.0};
  s.network = n;
  s.t_end = 20.0;
  auto m = make_model(s);
  // make the compartments differ so the exchange has work to do
  auto y0 = initial_state(s, *m);
  for (int c = 0; c < m->layout().cells; ++c) y0[m->layout().n(c, 1)] *= 0.1;
  IntegratorOptions opt;
  opt.rtol = 1e-8;
  opt.atol.assign(m->layout().size(), 1.0);
  CvodeIntegrator cv(*m, 0.0, y0, opt);
  cv.advance(s.t_end);
  const auto y = cv.state();
  double before = 0, after = 0;
  for (int c = 0; c < m->layout().cells; ++c)
    for (int k = 0; k < 3; ++k) {
      before += n.volume[static_cast<std::size_t>(k)] * y0[m->layout().n(c, k)];
      after += n.volume[static_cast<std::size_t>(k)] * y[m->layout().n(c, k)];
    }
  EXPECT_NEAR(after / before, 1.0, 1e-12);
  // and the loop mixed them: compartment b approaches the others
  EXPECT_GT(moment(m->grid(), m->layout(), y.data(), 1, 0, 0), 0.5 * moment(m->grid(), m->layout(), y.data(), 0, 0, 0));
}

TEST(Exchange, NetworkValidationNamesTheEntry) {
  auto n = two(1e-4, 1e-4, -1e-5, 0.0);
  try {
    n.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Q[0][1]"), std::string::npos) << e.what();
  }
  auto v = two(0.0, 1e-4, 0, 0);
  EXPECT_THROW(v.validate(), std::invalid_argument);
}
