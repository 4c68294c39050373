#include "pbm/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <fmt/format.h>
#include <Eigen/Core>
#include <Eigen/LU>

namespace hsgsim::pbm {

namespace {
// A SUNLinearSolver that wraps SPGMR and corrects each solution x of M x = b (M = I - gamma J)
// so that w . x = w . b for every exact linear invariant w of the problem (w^T J = 0, so
// w^T M = w^T): the Newton iterates then keep the invariants to round-off, whatever the
// Krylov tolerance. The correction x_j += a_j sum_i lambda_i w_ij, a_j = |x_j| + |b_j|,
// is the smallest in the metric sum_j dx_j^2 / a_j: relative to the correction itself, so
// it goes where the solution changes and never into components that do not move (such as
// an empty outside accumulator). Solving for lambda:
// (W^T A W) lambda = W^T (b - x), A = diag(a). With IntegratorOptions::invariant_metric m,
// a_j = (|x_j| + |b_j|) m_j: m_j = 1 / (the mass a unit of component j carries) makes the
// correction of a mass invariant the same fraction of every component's step (without it
// the share of component j goes as w_j^2 a_j, and components of very different weights -
// a granule number per section against an outside mass in kg - are compared in different
// units: every correction went into the outside accumulators, as noise of either sign).
struct Conserving {
  SUNLinearSolver inner = nullptr;
  const OdeProblem* problem = nullptr;
  std::vector<double> wb, a, dense;  // scratch, kept between solves
  std::vector<std::vector<std::size_t>> sets;
  std::string* pending = nullptr;    // where an exception's text goes (the integrator reports it)
  const std::vector<double>* metric = nullptr;  // IntegratorOptions::invariant_metric (empty: 1)
};
Conserving* content(SUNLinearSolver S) { return static_cast<Conserving*>(S->content); }

SUNLinearSolver_Type cons_type(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
SUNLinearSolver_ID cons_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int cons_setatimes(SUNLinearSolver S, void* d, SUNATimesFn f) { return SUNLinSolSetATimes(content(S)->inner, d, f); }
int cons_setprec(SUNLinearSolver S, void* d, SUNPSetupFn ps, SUNPSolveFn pv) {
  return SUNLinSolSetPreconditioner(content(S)->inner, d, ps, pv);
}
int cons_setscaling(SUNLinearSolver S, N_Vector s1, N_Vector s2) {
  return SUNLinSolSetScalingVectors(content(S)->inner, s1, s2);
}
int cons_setzeroguess(SUNLinearSolver S, sunbooleantype z) { return SUNLinSolSetZeroGuess(content(S)->inner, z); }
int cons_initialize(SUNLinearSolver S) { return SUNLinSolInitialize(content(S)->inner); }
int cons_setup(SUNLinearSolver S, SUNMatrix A) { return SUNLinSolSetup(content(S)->inner, A); }
int cons_numiters(SUNLinearSolver S) { return SUNLinSolNumIters(content(S)->inner); }
sunrealtype cons_resnorm(SUNLinearSolver S) { return SUNLinSolResNorm(content(S)->inner); }
sunindextype cons_lastflag(SUNLinearSolver S) { return SUNLinSolLastFlag(content(S)->inner); }
int cons_space(SUNLinearSolver S, long* lrw, long* liw) { return SUNLinSolSpace(content(S)->inner, lrw, liw); }
N_Vector cons_resid(SUNLinearSolver S) { return SUNLinSolResid(content(S)->inner); }
int cons_free(SUNLinearSolver S) {
  if (!S) return 0;
  if (auto* c = content(S)) {
    if (c->inner) SUNLinSolFree(c->inner);
    delete c;
  }
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return 0;
}

// The correction for one set of invariants (all of one compartment, or the global ones):
// a Gram system of at most three unknowns.
void correct(const std::vector<LinearInvariant>& inv, const std::vector<std::size_t>& set, const std::vector<double>& wb,
             const double* a, std::vector<double>& dense, double* x) {
  const auto m = static_cast<Eigen::Index>(set.size());
  Eigen::VectorXd r(m);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index ii = 0; ii < m; ++ii) {
    const LinearInvariant& wi = inv[set[static_cast<std::size_t>(ii)]];
    double wx = 0.0;
    for (std::size_t p = 0; p < wi.index.size(); ++p) wx += wi.weight[p] * x[wi.index[p]];
    r(ii) = wb[set[static_cast<std::size_t>(ii)]] - wx;
    for (std::size_t p = 0; p < wi.index.size(); ++p) dense[wi.index[p]] = wi.weight[p] * a[wi.index[p]];
    for (Eigen::Index kk = 0; kk < m; ++kk) {
      const LinearInvariant& wk = inv[set[static_cast<std::size_t>(kk)]];
      double g = 0.0;
      for (std::size_t p = 0; p < wk.index.size(); ++p) g += dense[wk.index[p]] * wk.weight[p];
      G(ii, kk) = g;
    }
    for (std::size_t j : wi.index) dense[j] = 0.0;
  }
  // Jacobi scaling (the invariants' weights differ by many orders of magnitude); an
  // invariant with nothing to correct (a = 0 on its support) needs no correction
  Eigen::VectorXd sc(m);
  for (Eigen::Index k = 0; k < m; ++k) sc(k) = G(k, k) > 0.0 ? 1.0 / std::sqrt(G(k, k)) : 0.0;
  const Eigen::MatrixXd Gs = sc.asDiagonal() * G * sc.asDiagonal();
  const Eigen::VectorXd lam = sc.asDiagonal() * Gs.fullPivLu().solve(Eigen::VectorXd(sc.asDiagonal() * r));
  if (!lam.allFinite()) throw std::runtime_error("invariant correction: not finite");
  for (Eigen::Index ii = 0; ii < m; ++ii) {
    const LinearInvariant& wi = inv[set[static_cast<std::size_t>(ii)]];
    for (std::size_t p = 0; p < wi.index.size(); ++p) x[wi.index[p]] += lam(ii) * wi.weight[p] * a[wi.index[p]];
  }
}

// Sets of invariants with overlapping supports: every group its own (compartments are
// disjoint), or all of them together when one is global (group -1).
void invariant_sets(const std::vector<LinearInvariant>& inv, std::vector<std::vector<std::size_t>>& sets) {
  const std::size_t m = inv.size();
  bool global = false;
  for (const auto& w : inv) global = global || w.group < 0;
  sets.clear();
  if (global) {
    sets.emplace_back();
    for (std::size_t i = 0; i < m; ++i) sets.back().push_back(i);
    return;
  }
  std::map<int, std::size_t> at;
  for (std::size_t i = 0; i < m; ++i) {
    auto [it, fresh] = at.try_emplace(inv[i].group, sets.size());
    if (fresh) sets.emplace_back();
    sets[it->second].push_back(i);
  }
}

int cons_solve(SUNLinearSolver S, SUNMatrix A, N_Vector xv, N_Vector bv, sunrealtype tol) {
  Conserving& c = *content(S);
  try {
    const auto& inv = c.problem->invariants();
    const std::size_t m = inv.size();
    const double* b = N_VGetArrayPointer(bv);
    const auto n = static_cast<std::size_t>(N_VGetLength(bv));
    if (m > 0) {
      c.wb.assign(m, 0.0);
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t p = 0; p < inv[i].index.size(); ++p) c.wb[i] += inv[i].weight[p] * b[inv[i].index[p]];
      c.a.assign(b, b + n);
    }
    const int flag = SUNLinSolSolve(c.inner, A, xv, bv, tol);
    if (flag < 0 || m == 0) return flag;
    double* x = N_VGetArrayPointer(xv);
    const bool scaled = c.metric && !c.metric->empty();
    for (std::size_t j = 0; j < n; ++j) c.a[j] = (std::abs(c.a[j]) + std::abs(x[j])) * (scaled ? (*c.metric)[j] : 1.0);
    c.dense.assign(n, 0.0);
    invariant_sets(inv, c.sets);
    for (const auto& set : c.sets) correct(inv, set, c.wb, c.a.data(), c.dense, x);
    return flag;
  } catch (const std::exception& e) {
    if (c.pending) *c.pending = std::string("linear solve: ") + e.what();
  } catch (...) {
    if (c.pending) *c.pending = "linear solve: unknown exception";
  }
  return SUNLS_PSOLVE_FAIL_UNREC;
}

SUNLinearSolver make_conserving(SUNLinearSolver inner, const OdeProblem* problem, SUNContext ctx, std::string* pending,
                                const std::vector<double>* metric) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new Conserving{inner, problem, {}, {}, {}, {}, pending, metric};
  S->ops->gettype = cons_type;
  S->ops->getid = cons_id;
  S->ops->setatimes = cons_setatimes;
  S->ops->setpreconditioner = cons_setprec;
  S->ops->setscalingvectors = cons_setscaling;
  S->ops->setzeroguess = cons_setzeroguess;
  S->ops->initialize = cons_initialize;
  S->ops->setup = cons_setup;
  S->ops->solve = cons_solve;
  S->ops->numiters = cons_numiters;
  S->ops->resnorm = cons_resnorm;
  S->ops->lastflag = cons_lastflag;
  S->ops->space = cons_space;
  S->ops->resid = cons_resid;
  S->ops->free = cons_free;
  return S;
}
}  // namespace

struct CvodeIntegrator::Impl {
  OdeProblem* problem = nullptr;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr, constraints = nullptr;
  N_Vector yout = nullptr;  // the state at the last output time (an interpolation between steps)
  double tn = 0.0;          // CVODE's own time: the end of the last internal step
  bool segment_open = false;  // begin_segment and the stop time are set for [tn, next breakpoint]
  std::vector<double> out_corr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  std::string pending;      // exception text from a callback
  std::string cvode_msg;    // CVODE's last error message
  std::vector<double> breaks;  // breakpoints after t0, ascending
  double t0 = 0.0;
  IntegratorStats base;     // counters before the last CVodeReInit
  long max_steps = 0;       // internal steps allowed per advance()
  std::function<bool(double, std::span<const double>)> stop;
  // positivity projection
  std::vector<double> must_be_nonnegative;  // OdeProblem::nonnegative()
  std::vector<double> floor;                // the projection acts below -undershoot_allowed
  std::vector<double> metric;               // IntegratorOptions::invariant_metric
  std::vector<double> proj_x, proj_a, proj_wb, proj_dense;
  std::vector<std::vector<std::size_t>> proj_sets;
  long projections = 0;
  double undershoot = 0.0;
  long undershoot_at = -1;
  double undershoot_t = std::numeric_limits<double>::quiet_NaN();

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (constraints) N_VDestroy(constraints);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (yout) N_VDestroy(yout);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      const auto n = static_cast<std::size_t>(N_VGetLength(y));
      double* out = N_VGetArrayPointer(ydot);
      self->problem->rhs(t, N_VGetArrayPointer(y), out);
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(out[i])) return 1;  // recoverable: CVODE retries with a smaller step
      return 0;
    } catch (const std::exception& e) {
      self->pending = e.what();
    } catch (...) {
      self->pending = "unknown exception in the right-hand side";
    }
    return -1;
  }
  static int psetup(sunrealtype t, N_Vector y, N_Vector, sunbooleantype, sunbooleantype* jcur, sunrealtype gamma,
                    void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      *jcur = SUNTRUE;
      return self->problem->precondition_setup(t, N_VGetArrayPointer(y), gamma) ? 0 : 1;
    } catch (const std::exception& e) {
      self->pending = e.what();
    } catch (...) {
      self->pending = "unknown exception in the preconditioner setup";
    }
    return -1;
  }
  static int psolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype, sunrealtype, int, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      self->problem->precondition_solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
      return 0;
    } catch (const std::exception& e) {
      self->pending = e.what();
    } catch (...) {
      self->pending = "unknown exception in the preconditioner solve";
    }
    return -1;
  }
  // The positivity projection (IntegratorOptions::positivity_projection): corr such that
  // y + corr >= 0 where required and keeps every invariant of the problem.
  static int project(sunrealtype t, N_Vector ycur, N_Vector corr, sunrealtype, N_Vector, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      return self->positivity(t, N_VGetArrayPointer(ycur), N_VGetArrayPointer(corr));
    } catch (const std::exception& e) {
      self->pending = std::string("positivity projection: ") + e.what();
    } catch (...) {
      self->pending = "positivity projection: unknown exception";
    }
    return -1;
  }
  int positivity(double t, const double* yc, double* corr) {
    const std::size_t n = must_be_nonnegative.size();
    std::fill(corr, corr + n, 0.0);
    double low = 0.0;
    long at = -1;
    bool any = false;
    for (std::size_t j = 0; j < n; ++j)
      if (yc[j] < floor[j]) {
        any = true;
        if (yc[j] < low) {
          low = yc[j];
          at = static_cast<long>(j);
        }
      }
    if (!any) return 0;  // nothing below its floor: no correction
    ++projections;
    if (low < undershoot) {
      undershoot = low;
      undershoot_at = at;
      undershoot_t = t;
    }
    proj_x.assign(yc, yc + n);
    for (std::size_t j = 0; j < n; ++j)
      if (proj_x[j] < floor[j]) proj_x[j] = 0.0;
    const auto& inv = problem->invariants();
    if (!inv.empty()) {
      // w . x = w . y again, by x_j += a_j sum_i lambda_i w_ij with a_j = |x_j| metric_j: a
      // relative change of every component, so a zeroed one stays zero and a positive one
      // positive unless the correction is of its own size; with metric_j = 1 / (the mass a
      // unit of component j carries) a mass invariant scales every component alike (without
      // it, the correction would go where w_j^2 |x_j| is largest: the largest sections)
      proj_wb.assign(inv.size(), 0.0);
      for (std::size_t i = 0; i < inv.size(); ++i)
        for (std::size_t p = 0; p < inv[i].index.size(); ++p) proj_wb[i] += inv[i].weight[p] * yc[inv[i].index[p]];
      proj_a.resize(n);
      for (std::size_t j = 0; j < n; ++j) proj_a[j] = std::abs(proj_x[j]) * (metric.empty() ? 1.0 : metric[j]);
      proj_dense.assign(n, 0.0);
      invariant_sets(inv, proj_sets);
      for (const auto& set : proj_sets) correct(inv, set, proj_wb, proj_a.data(), proj_dense, proj_x.data());
      for (std::size_t j = 0; j < n; ++j)
        if (proj_x[j] < floor[j]) return 1;  // too large: CVODE retries with a smaller step
    }
    for (std::size_t j = 0; j < n; ++j) corr[j] = proj_x[j] - yc[j];
    return 0;
  }
  // The state at the end of the last step into yout.
  void at_step() {
    const auto n = static_cast<std::size_t>(N_VGetLength(y));
    std::copy(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n, N_VGetArrayPointer(yout));
  }
  // The state at tout (tout <= tn) into yout: the step's own at tn, else CVODE's
  // interpolant, kept >= 0 like every step.
  // False (pending says why) when the interpolant cannot be made >= 0 keeping the invariants.
  bool output(double tout) {
    if (tout == tn) {
      at_step();
      return true;
    }
    check(CVodeGetDky(mem, tout, 0, yout), "CVodeGetDky");
    if (must_be_nonnegative.empty()) return true;
    const auto n = static_cast<std::size_t>(N_VGetLength(y));
    double* o = N_VGetArrayPointer(yout);
    out_corr.resize(n);
    if (positivity(tout, o, out_corr.data()) != 0) {
      pending = fmt::format("the state interpolated at t = {:.6g} s lies so far below 0 that number and mass cannot be kept by the positivity projection", tout);
      return false;
    }
    for (std::size_t j = 0; j < n; ++j) o[j] += out_corr[j];
    return true;
  }
  static void error_handler(int, const char* module, const char* function, char* msg, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    self->cvode_msg = fmt::format("{}:{}: {}", module ? module : "", function ? function : "", msg ? msg : "");
  }

  void check(int flag, const char* call) const {
    if (flag < 0) {
      char* name = CVodeGetReturnFlagName(flag);
      const std::string n = name ? name : "?";
      std::free(name);
      throw std::runtime_error(fmt::format("CVODE setup failed: {} returned {} ({}){}", call, flag, n,
                                           cvode_msg.empty() ? "" : ": " + cvode_msg));
    }
  }
};

CvodeIntegrator::CvodeIntegrator(OdeProblem& problem, double t0, std::span<const double> y0, const IntegratorOptions& opt)
    : impl_(std::make_unique<Impl>()), t_(t0) {
  Impl& m = *impl_;
  m.problem = &problem;
  const auto n = static_cast<sunindextype>(problem.size());
  if (y0.size() != problem.size() || opt.atol.size() != problem.size())
    throw std::invalid_argument(fmt::format("integrator: state has {} entries, atol {}, the problem {}", y0.size(),
                                            opt.atol.size(), problem.size()));
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &m.ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
#else
  if (SUNContext_Create(nullptr, &m.ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
#endif
  m.y = N_VNew_Serial(n, m.ctx);
  m.yout = N_VNew_Serial(n, m.ctx);
  m.atol = N_VNew_Serial(n, m.ctx);
  if (!m.y || !m.yout || !m.atol) throw std::runtime_error("N_VNew_Serial failed");
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(m.y));
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(m.yout));
  std::copy(opt.atol.begin(), opt.atol.end(), N_VGetArrayPointer(m.atol));

  m.mem = CVodeCreate(CV_BDF, m.ctx);
  if (!m.mem) throw std::runtime_error("CVodeCreate failed");
  m.check(CVodeSetErrHandlerFn(m.mem, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  m.check(CVodeInit(m.mem, &Impl::rhs, t0, m.y), "CVodeInit");
  m.check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  m.check(CVodeSVtolerances(m.mem, opt.rtol, m.atol), "CVodeSVtolerances");
  SUNLinearSolver gmres = SUNLinSol_SPGMR(m.y, SUN_PREC_LEFT, opt.krylov_dim, m.ctx);
  if (!gmres) throw std::runtime_error("SUNLinSol_SPGMR failed");
  if (!opt.invariant_metric.empty() && opt.invariant_metric.size() != problem.size())
    throw std::invalid_argument(fmt::format("integrator: invariant_metric has {} entries, the problem {}", opt.invariant_metric.size(), problem.size()));
  m.metric = opt.invariant_metric;
  m.ls = make_conserving(gmres, &problem, m.ctx, &m.pending, &m.metric);
  if (!m.ls) {
    SUNLinSolFree(gmres);
    throw std::runtime_error("SUNLinSolNewEmpty failed");
  }
  m.check(CVodeSetLinearSolver(m.mem, m.ls, nullptr), "CVodeSetLinearSolver");
  m.check(CVodeSetPreconditioner(m.mem, &Impl::psetup, &Impl::psolve), "CVodeSetPreconditioner");
  if (opt.max_steps < 1) throw std::invalid_argument(fmt::format("integrator: max_steps = {}; allowed: >= 1", opt.max_steps));
  m.max_steps = opt.max_steps;
  m.stop = opt.stop;
  if (opt.max_step > 0.0) m.check(CVodeSetMaxStep(m.mem, opt.max_step), "CVodeSetMaxStep");
  if (opt.nonnegative) {
    m.constraints = N_VNew_Serial(n, m.ctx);
    const auto c = problem.nonnegative();
    std::copy(c.begin(), c.end(), N_VGetArrayPointer(m.constraints));
    m.check(CVodeSetConstraints(m.mem, m.constraints), "CVodeSetConstraints");
  } else if (opt.positivity_projection) {
    m.must_be_nonnegative = problem.nonnegative();
    if (m.must_be_nonnegative.size() != problem.size())
      throw std::invalid_argument(fmt::format("integrator: nonnegative() has {} entries, the problem {}", m.must_be_nonnegative.size(), problem.size()));
    if (!opt.undershoot_allowed.empty() && opt.undershoot_allowed.size() != problem.size())
      throw std::invalid_argument(fmt::format("integrator: undershoot_allowed has {} entries, the problem {}", opt.undershoot_allowed.size(), problem.size()));
    m.floor.assign(problem.size(), -std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < problem.size(); ++j)
      if (m.must_be_nonnegative[j] != 0.0) m.floor[j] = opt.undershoot_allowed.empty() ? 0.0 : -std::abs(opt.undershoot_allowed[j]);
    m.check(CVodeSetProjFn(m.mem, &Impl::project), "CVodeSetProjFn");
    // the error test judges the step itself; the projection only removes what lies below 0
    m.check(CVodeSetProjErrEst(m.mem, SUNFALSE), "CVodeSetProjErrEst");
  }
  if (opt.eps_lin > 0.0) m.check(CVodeSetEpsLin(m.mem, opt.eps_lin), "CVodeSetEpsLin");
  if (opt.max_order < 1 || opt.max_order > 5)
    throw std::invalid_argument(fmt::format("integrator: max_order = {}; allowed: 1..5", opt.max_order));
  m.check(CVodeSetMaxOrd(m.mem, opt.max_order), "CVodeSetMaxOrd");
  m.t0 = t0;
  m.tn = t0;
  for (double b : problem.breakpoints())
    if (b > t0) m.breaks.push_back(b);
}

CvodeIntegrator::~CvodeIntegrator() = default;

std::span<const double> CvodeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->yout), static_cast<std::size_t>(N_VGetLength(impl_->yout))};
}

bool CvodeIntegrator::advance(double tout) {
  Impl& m = *impl_;
  long steps = 0;
  auto fail = [&](int flag) {
    m.at_step();  // CVODE leaves the last successful step's state in y
    t_ = m.tn;
    char* name = CVodeGetReturnFlagName(flag);
    const std::string nm = name ? name : "?";
    std::free(name);
    const std::string why = !m.pending.empty() ? m.pending : m.cvode_msg;
    throw SolverError(fmt::format("CVODE failed at t = {:.6g} s: {} ({}){}", m.tn, nm, flag, why.empty() ? "" : ": " + why), m.tn);
  };
  while (m.tn < tout) {
    // CVODE never steps past the next breakpoint (its stop time); it may step past tout
    double next_break = 1e300;
    for (double b : m.breaks)
      if (b > m.tn) { next_break = b; break; }
    if (!m.segment_open) {
      m.check(CVodeSetStopTime(m.mem, next_break), "CVodeSetStopTime");
      double seg_start = m.t0;
      for (double b : m.breaks)
        if (b <= m.tn) seg_start = b;
      m.problem->begin_segment(seg_start, next_break >= 1e300 ? HUGE_VAL : next_break);
      m.segment_open = true;
    }
    // one internal step at a time, so that the stop callback is heard between any two
    if (m.stop && m.stop(m.tn, std::span<const double>(N_VGetArrayPointer(m.y), static_cast<std::size_t>(N_VGetLength(m.y))))) {
      m.at_step();
      t_ = m.tn;
      return false;
    }
    if (steps >= m.max_steps) {
      m.pending = fmt::format("{} internal steps from t = {:.6g} s without reaching t = {:.6g} s (max_steps)", m.max_steps, t_, tout);
      fail(CV_TOO_MUCH_WORK);
    }
    sunrealtype t = m.tn;
    m.pending.clear();
    m.cvode_msg.clear();
    const int flag = CVode(m.mem, tout, m.y, &t, CV_ONE_STEP);
    if (flag < 0) fail(flag);
    ++steps;
    m.tn = t;
    if (flag == CV_TSTOP_RETURN || m.tn >= next_break) {  // the right-hand side jumps here: restart the BDF history
      m.tn = next_break;
      const bool past = m.tn > tout;
      if (past && !m.output(tout)) fail(CV_PROJFUNC_FAIL);  // the interpolant goes with the history
      m.base = stats();
      m.check(CVodeReInit(m.mem, m.tn, m.y), "CVodeReInit");
      m.segment_open = false;
      if (past) {
        t_ = tout;
        return true;
      }
    }
  }
  if (!m.output(tout)) fail(CV_PROJFUNC_FAIL);
  t_ = tout;
  return true;
}

IntegratorStats CvodeIntegrator::stats() const {
  IntegratorStats s;
  void* mem = impl_->mem;
  const IntegratorStats& b = impl_->base;
  CVodeGetNumSteps(mem, &s.steps);
  CVodeGetNumRhsEvals(mem, &s.rhs_evals);
  CVodeGetNumLinRhsEvals(mem, &s.lin_rhs_evals);
  CVodeGetNumLinIters(mem, &s.lin_iters);
  CVodeGetNumPrecEvals(mem, &s.prec_setups);
  CVodeGetNumPrecSolves(mem, &s.prec_solves);
  CVodeGetNumErrTestFails(mem, &s.err_test_fails);
  CVodeGetNumNonlinSolvConvFails(mem, &s.nonlin_conv_fails);
  CVodeGetNumLinConvFails(mem, &s.lin_conv_fails);
  s.steps += b.steps; s.rhs_evals += b.rhs_evals; s.lin_rhs_evals += b.lin_rhs_evals; s.lin_iters += b.lin_iters;
  s.prec_setups += b.prec_setups; s.prec_solves += b.prec_solves; s.err_test_fails += b.err_test_fails;
  s.nonlin_conv_fails += b.nonlin_conv_fails; s.lin_conv_fails += b.lin_conv_fails;
  s.projections = impl_->projections;
  s.largest_undershoot = impl_->undershoot;
  s.undershoot_index = impl_->undershoot_at;
  s.undershoot_time = impl_->undershoot_t;
  return s;
}

}  // namespace hsgsim::pbm
