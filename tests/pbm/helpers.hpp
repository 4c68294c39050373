#pragma once
// Shared helpers of the population-balance tests.
#include <cmath>
#include <vector>

#include "pbm/problem.hpp"
#include "pbm/summary.hpp"

namespace hsgsim::pbm::test {

//! A 1D (no liquid) single-compartment problem with an exponential initial distribution.
inline PbmSpec exponential_1d(double N0, double v0, double min, double ratio, int sections) {
  PbmSpec s;
  s.solid = {min, ratio, sections};
  s.liquid = {0.0, 2.0, 0};
  s.initial.shape = InitialShape::exponential;
  s.initial.number = N0;
  s.initial.solid_mass = v0;
  s.rtol = 1e-8;
  return s;
}

//! Runs the spec to t_end and returns the final state (fails the test on solver failure).
inline std::vector<double> run_final(const PbmSpec& s, std::unique_ptr<Model>* keep = nullptr) {
  auto m = make_model(s);
  PbmResult r = integrate(s, *m);
  if (r.failed) throw std::runtime_error(r.failure);
  if (keep) *keep = std::move(m);
  return r.state.back();
}

//! Total moment including the outside accumulators for the mass moments (exact invariants).
inline double total_solid(const Model& m, const std::vector<double>& y, int k = 0) {
  return moment(m.grid(), m.layout(), y.data(), k, 1, 0) + y[m.layout().out(k, kOutSolid)];
}
inline double total_liquid(const Model& m, const std::vector<double>& y, int k = 0) {
  return moment(m.grid(), m.layout(), y.data(), k, 0, 1) + y[m.layout().out(k, kOutLiquid)];
}

inline double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace hsgsim::pbm::test
