#include "pbm/problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pbm/mechanisms/aggregation.hpp"
#include "pbm/mechanisms/deposit.hpp"

namespace hsgsim::pbm {

Grid make_grid(const PbmSpec& s) {
  Axis solid = Axis::geometric(s.solid.min, s.solid.ratio, s.solid.sections, false);
  Axis liquid = s.liquid.sections > 0 ? Axis::geometric(s.liquid.min, s.liquid.ratio, s.liquid.sections, true) : Axis::none();
  return Grid(std::move(solid), std::move(liquid));
}

std::unique_ptr<Model> make_model(const PbmSpec& s) {
  auto model = std::make_unique<Model>(make_grid(s), s.network);
  const int K = s.network.size();
  if (s.aggregation) {
    if (static_cast<int>(s.aggregation->scale.size()) != K)
      throw std::invalid_argument(fmt::format("aggregation: {} kernel scales for {} compartments", s.aggregation->scale.size(), K));
    const auto kernel = make_kernel(s.aggregation->kernel, s.material);
    model->add(std::make_unique<Aggregation>(model->grid(), *kernel, s.aggregation->scale));
  }
  for (const auto& g : s.growth) model->add(std::make_unique<Growth>(model->grid(), g));
  for (const auto& n : s.nucleation) model->add(std::make_unique<Nucleation>(model->grid(), n));
  return model;
}

namespace {
double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Number and first moment of a normalised 1D density on [a, b).
struct Piece { double number, mass; };
Piece exponential_piece(double a, double b, double mean) {
  const double ea = std::exp(-a / mean);
  const double eb = std::isfinite(b) ? std::exp(-b / mean) : 0.0;
  const double mb = std::isfinite(b) ? (b + mean) * eb : 0.0;
  return {ea - eb, (a + mean) * ea - mb};
}
Piece lognormal_piece(double a, double b, double median, double sigma_g) {
  const double mu = std::log(median), s = std::log(sigma_g);
  auto F = [&](double x, double shift) {
    if (x <= 0.0) return 0.0;
    if (!std::isfinite(x)) return 1.0;
    return phi((std::log(x) - mu - shift) / s);
  };
  const double mean = std::exp(mu + 0.5 * s * s);
  return {F(b, 0.0) - F(a, 0.0), mean * (F(b, s * s) - F(a, s * s))};
}

// Adds granules (number, solid, liquid per m^3) lying in cell (i, j) or beyond the grid.
void place(const Grid& g, const Layout& L, int k, double n, double x, double y, double* state) {
  if (!(n > 0.0)) return;
  const int i = g.solid().locate(x / n), j = g.liquid().locate(y / n);
  if (i >= g.ns() || j >= g.nl()) {
    state[L.out(k, kOutNumber)] += n;
    state[L.out(k, kOutSolid)] += x;
    state[L.out(k, kOutLiquid)] += y;
    return;
  }
  deposit(g, L, i, j, k, n, x, y, state);
}
}  // namespace

std::vector<double> initial_state(const PbmSpec& s, const Model& m) {
  const Grid& g = m.grid();
  const Layout& L = m.layout();
  std::vector<double> y(L.size(), 0.0);
  const InitialSpec& in = s.initial;
  if (!(in.number >= 0.0) || !std::isfinite(in.number))
    throw std::invalid_argument(fmt::format("initial number = {} 1/m3; allowed: finite and >= 0", in.number));
  const double inf = std::numeric_limits<double>::infinity();
  const bool two_d = g.two_dimensional();
  // solid edges plus an extra [last edge, inf) piece booked outside; the part of the
  // distribution below the first edge is not represented
  std::vector<double> se = g.solid().edges();
  se.push_back(inf);
  std::vector<double> le = two_d ? g.liquid().edges() : std::vector<double>{0.0};
  if (two_d) le.push_back(inf);
  const int nsx = static_cast<int>(se.size()) - 1;
  const int nly = two_d ? static_cast<int>(le.size()) - 1 : 1;

  for (int k = 0; k < L.K; ++k) {
    switch (in.shape) {
      case InitialShape::exponential: {
        if (in.number == 0.0) break;
        if (!(in.solid_mass > 0.0)) throw std::invalid_argument("initial solid_mass must be > 0 for an exponential distribution");
        if (two_d && !(in.liquid_mass > 0.0))
          throw std::invalid_argument("initial liquid_mass must be > 0 for a 2D exponential distribution (use monodisperse or table for dry granules)");
        for (int i = 0; i < nsx; ++i) {
          const Piece px = exponential_piece(se[static_cast<std::size_t>(i)], se[static_cast<std::size_t>(i) + 1], in.solid_mass);
          for (int j = 0; j < nly; ++j) {
            Piece py{1.0, 0.0};
            if (two_d) py = exponential_piece(le[static_cast<std::size_t>(j)], le[static_cast<std::size_t>(j) + 1], in.liquid_mass);
            const double n = in.number * px.number * py.number;
            place(g, L, k, n, in.number * px.mass * py.number, in.number * px.number * py.mass, y.data());
          }
        }
        break;
      }
      case InitialShape::lognormal: {
        if (in.number == 0.0) break;
        if (!(in.solid_mass > 0.0)) throw std::invalid_argument("initial solid_mass must be > 0 for a lognormal distribution");
        if (!(in.sigma_g > 1.0)) throw std::invalid_argument(fmt::format("initial sigma_g = {}; allowed: > 1", in.sigma_g));
        const double ratio = two_d ? in.liquid_mass / in.solid_mass : 0.0;
        for (int i = 0; i < nsx; ++i) {
          const Piece p = lognormal_piece(se[static_cast<std::size_t>(i)], se[static_cast<std::size_t>(i) + 1], in.solid_mass, in.sigma_g);
          place(g, L, k, in.number * p.number, in.number * p.mass, in.number * p.mass * ratio, y.data());
        }
        break;
      }
      case InitialShape::monodisperse:
        if (in.number > 0.0 && !(in.solid_mass > 0.0)) throw std::invalid_argument("initial solid_mass must be > 0");
        place(g, L, k, in.number, in.number * in.solid_mass, in.number * (two_d ? in.liquid_mass : 0.0), y.data());
        break;
      case InitialShape::table:
        for (const auto& r : in.rows) {
          if (!(r.number >= 0.0) || !(r.solid_mass > 0.0) || !(r.liquid_mass >= 0.0))
            throw std::invalid_argument(fmt::format("initial table row ({}, {}, {}): masses must be > 0 (solid), >= 0 (liquid) and number >= 0",
                                                    r.solid_mass, r.liquid_mass, r.number));
          place(g, L, k, r.number, r.number * r.solid_mass, r.number * (two_d ? r.liquid_mass : 0.0), y.data());
        }
        break;
    }
  }
  return y;
}

double reference_number(const PbmSpec& s, const std::vector<double>& y0, const Model& m) {
  double ref = 0.0;
  const Layout& L = m.layout();
  for (int k = 0; k < L.K; ++k) {
    double n = 0.0;
    for (int c = 0; c < L.cells; ++c) n += y0[L.n(c, k)];
    ref = std::max(ref, n);
  }
  for (const auto& nu : s.nucleation) {
    const double dur = std::min(nu.end, s.t_end) - std::max(nu.start, s.t_start);
    if (dur > 0.0) ref = std::max(ref, nu.rate * dur);
  }
  return ref > 0.0 ? ref : 1.0;
}

ReferenceMass reference_mass(const PbmSpec& s, const std::vector<double>& y0, const Model& m) {
  ReferenceMass ref;
  const Grid& g = m.grid();
  const Layout& L = m.layout();
  for (int k = 0; k < L.K; ++k) {
    double xs = y0[L.out(k, kOutSolid)], yl = y0[L.out(k, kOutLiquid)];
    for (int c = 0; c < L.cells; ++c) {
      xs += y0[L.n(c, k)] * g.xs(c);
      yl += y0[L.n(c, k)] * g.yl(c);
    }
    ref.solid = std::max(ref.solid, xs);
    ref.liquid = std::max(ref.liquid, yl);
  }
  for (const auto& nu : s.nucleation) {
    const double dur = std::min(nu.end, s.t_end) - std::max(nu.start, s.t_start);
    if (dur > 0.0) {
      ref.solid = std::max(ref.solid, nu.rate * dur * nu.solid_mass);
      ref.liquid = std::max(ref.liquid, nu.rate * dur * nu.liquid_mass);
    }
  }
  return ref;
}

std::vector<double> absolute_tolerances(const PbmSpec& s, const std::vector<double>& y0, const Model& m, double atol) {
  const Grid& g = m.grid();
  const Layout& L = m.layout();
  const ReferenceMass ref = reference_mass(s, y0, m);
  const double mref = ref.solid + ref.liquid;
  std::vector<double> a(L.size(), atol);
  double sum_x = 0.0, sum_y = 0.0;  // the cells' tolerances in mass
  for (int c = 0; c < L.cells; ++c) {
    const double per_granule = g.xs(c) + g.yl(c);
    const double v = mref > 0.0 ? std::min(atol, 1e-8 * mref / per_granule) : atol;
    for (int k = 0; k < L.K; ++k) a[L.n(c, k)] = v;
    sum_x += v * g.xs(c);
    sum_y += v * g.yl(c);
  }
  // the outside masses are the complement of the grid's (the invariants): as tight as the
  // sum of the cells' mass tolerances
  for (int k = 0; k < L.K; ++k) {
    a[L.out(k, kOutSolid)] = sum_x;
    a[L.out(k, kOutLiquid)] = sum_y > 0.0 ? sum_y : sum_x;
  }
  return a;
}

double absolute_tolerance(const PbmSpec& s, const std::vector<double>& y0, const Model& m) {
  return s.atol ? *s.atol : 1e-10 * reference_number(s, y0, m);
}

IntegratorOptions integrator_options(const PbmSpec& s, const Model& m, const std::vector<double>& y0) {
  const Grid& g = m.grid();
  const Layout& L = m.layout();
  IntegratorOptions opt;
  opt.rtol = s.rtol;
  opt.eps_lin = s.eps_lin;
  opt.nonnegative = s.constraints;
  opt.positivity_projection = !s.constraints;
  opt.max_steps = s.max_steps;
  opt.atol = absolute_tolerances(s, y0, m, absolute_tolerance(s, y0, m));
  // a section may undershoot 0 by its absolute tolerance (an error CVODE accepts); the
  // outside accumulators, integrals of rates >= 0, never
  opt.undershoot_allowed = opt.atol;
  opt.invariant_metric.assign(L.size(), 1.0);
  for (int k = 0; k < L.K; ++k) {
    for (int q = 0; q < 3; ++q) opt.undershoot_allowed[L.out(k, q)] = 0.0;
    for (int c = 0; c < L.cells; ++c) opt.invariant_metric[L.n(c, k)] = 1.0 / (g.xs(c) + g.yl(c));
    opt.invariant_metric[L.out(k, kOutNumber)] = 1.0 / (g.solid().virtual_pivot() + g.liquid().virtual_pivot());
  }
  return opt;
}

PbmResult integrate(const PbmSpec& s, Model& model, const Observer& observe, const StopRequest& stop, const StateWatch& watch) {
  if (!(s.t_start >= 0.0) || !std::isfinite(s.t_start))
    throw std::invalid_argument(fmt::format("start time = {} s; allowed: finite and >= 0", s.t_start));
  if (!(s.t_end > s.t_start) || !std::isfinite(s.t_end))
    throw std::invalid_argument(fmt::format("end time = {} s; allowed: finite and > the start time {} s", s.t_end, s.t_start));
  if (s.outputs < 2) throw std::invalid_argument(fmt::format("outputs = {}; allowed: >= 2 (0 and the end time)", s.outputs));
  PbmResult r;
  const Grid& g = model.grid();
  const Layout& L = model.layout();
  std::vector<double> y0 = s.y0.empty() ? initial_state(s, model) : s.y0;
  if (y0.size() != L.size())
    throw std::invalid_argument(fmt::format("the given start state has {} components; the model has {}", y0.size(), L.size()));
  for (double v : y0)
    if (!std::isfinite(v)) throw std::invalid_argument("the given start state is not finite");
  r.atol = absolute_tolerance(s, y0, model);
  IntegratorOptions opt = integrator_options(s, model, y0);
  r.tolerances = opt.atol;
  // the stop request, and the grid's exhaustion (asked between internal steps)
  std::string exhausted;
  const auto& vol = model.volume();
  opt.stop = [&](double t, std::span<const double> y) {
    if (s.max_outside_fraction < 1.0) {
      double in = 0.0, out = 0.0;
      for (int k = 0; k < L.K; ++k) {
        double ink = 0.0;
        for (int c = 0; c < L.cells; ++c) ink += y[L.n(c, k)] * g.xs(c);
        in += vol[static_cast<std::size_t>(k)] * ink;
        out += vol[static_cast<std::size_t>(k)] * y[L.out(k, kOutSolid)];
      }
      if (out > s.max_outside_fraction * (in + out)) {
        const double top = g.solid().pivot(g.ns() - 1);
        exhausted = fmt::format(
            "the grid is exhausted at t = {:.6g} s: {:.4g} % of the solid mass has left it through its largest sections (limit {:g} %), "
            "so the granules in it no longer describe the vessel (its mass median lies beyond the largest solid pivot, {:.4g} kg, "
            "d = {:.4g} mm); give the solid-mass grid more sections or a larger ratio, or check the aggregation and growth rates",
            t, 100.0 * out / (in + out), 100.0 * s.max_outside_fraction, top, 1e3 * granule_diameter(top, 0.0, s.material));
        return true;
      }
    }
    return stop && stop(t);
  };
  r.time.push_back(s.t_start);
  r.state.push_back(y0);
  if (observe && !observe(s.t_start, r.stats)) return r;
  CvodeIntegrator cv(model, s.t_start, y0, opt);
  for (int o = 1; o < s.outputs; ++o) {
    const double t = o == s.outputs - 1 ? s.t_end : s.t_start + (s.t_end - s.t_start) * o / (s.outputs - 1);
    bool reached = false;
    try {
      reached = cv.advance(t);
    } catch (const SolverError& e) {
      r.failed = true;
      r.failure = e.what();
      r.failure_time = cv.time();
      r.last_good.assign(cv.state().begin(), cv.state().end());
      r.stats = cv.stats();
      return r;
    }
    r.stats = cv.stats();
    if (!reached) {
      r.last_good.assign(cv.state().begin(), cv.state().end());
      if (!exhausted.empty()) {
        r.failed = true;
        r.failure = exhausted;
        r.failure_time = cv.time();
      } else {
        r.stopped = true;
        r.stop_time = cv.time();
      }
      return r;
    }
    r.time.push_back(t);
    r.state.emplace_back(cv.state().begin(), cv.state().end());
    if (observe && !observe(t, r.stats)) break;
    if (watch && !watch(t, r.state.back())) break;
  }
  return r;
}

}  // namespace hsgsim::pbm
