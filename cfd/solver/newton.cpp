#include "cfd/solver/newton.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SparseLU>
#include <fmt/format.h>

namespace hsgsim::cfd {

namespace {
struct Stage {
  NewtonProblem& p;
  NewtonResult& r;
  const NewtonOptions& o;
  Eigen::SparseMatrix<double> J;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analysed = false;

  bool eval(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    ++r.residual_evaluations;
    return p.residual(v, out) && out.allFinite();
  }
  std::vector<std::pair<Eigen::Index, Eigen::VectorXd>> dense;
  // Solves J dx = -F; false if singular or not finite. J = J0 + U V^T with J0 the sparse
  // part plus the identity on the dense rows, U = [e_k], V = [d_k - e_k]:
  // J^-1 b = y - Z (I + V^T Z)^-1 V^T y, y = J0^-1 b, Z = J0^-1 U (Woodbury).
  bool step(const Eigen::VectorXd& x, const Eigen::VectorXd& F, Eigen::VectorXd& dx) {
    dense.clear();
    p.jacobian(x, F, J, dense);
    for (const auto& [k, d] : dense) J.coeffRef(k, k) = 1.0;
    if (!analysed) {
      lu.analyzePattern(J);
      analysed = true;
    }
    lu.factorize(J);
    if (lu.info() != Eigen::Success) return false;
    dx = lu.solve(-F);
    if (!dense.empty()) {
      const auto m = static_cast<Eigen::Index>(dense.size());
      Eigen::MatrixXd U = Eigen::MatrixXd::Zero(J.rows(), m), V(J.rows(), m);
      for (Eigen::Index i = 0; i < m; ++i) {
        U(dense[static_cast<std::size_t>(i)].first, i) = 1.0;
        V.col(i) = dense[static_cast<std::size_t>(i)].second;
        V(dense[static_cast<std::size_t>(i)].first, i) -= 1.0;
      }
      const Eigen::MatrixXd Z = lu.solve(U);
      const Eigen::MatrixXd S = Eigen::MatrixXd::Identity(m, m) + V.transpose() * Z;
      dx -= Z * S.fullPivLu().solve(V.transpose() * dx);
    }
    return dx.allFinite();
  }
};
}  // namespace

NewtonResult newton_solve(NewtonProblem& p, Eigen::VectorXd& x, const NewtonOptions& o) {
  NewtonResult r;
  const Eigen::Index n = x.size();
  Eigen::VectorXd F(n), Ft(n), xt(n), dx(n);
  Stage st{p, r, o, Eigen::SparseMatrix<double>(n, n), {}, false, {}};
  auto finish = [&](bool ok, std::string why) {
    r.converged = ok;
    r.message = std::move(why);
    if (F.size() == n && F.allFinite()) {
      r.residual = F.lpNorm<Eigen::Infinity>();
      F.cwiseAbs().maxCoeff(&r.worst);
    }
    return r;
  };

  // Newton with a line search; it gives up when ||F|| stagnates (less than 10 % decrease
  // over 4 iterations) or after max_iterations.
  std::string why1;
  int it = 0;
  std::vector<double> history;
  for (; it < o.max_iterations; ++it, ++r.iterations) {
    if (o.stop && o.stop()) {
      r.stopped = true;
      why1 = "stopped on request";
      break;
    }
    p.begin_iteration(x);
    if (!st.eval(x, F)) {
      why1 = "residual not finite";
      break;
    }
    if (F.lpNorm<Eigen::Infinity>() <= o.tolerance) return finish(true, "");
    history.push_back(F.norm());
    if (history.size() > 4 && history.back() > 0.9 * history[history.size() - 5]) {
      why1 = "stagnated";
      break;
    }
    if (!st.step(x, F, dx)) {
      why1 = "singular Jacobian";
      break;
    }
    const double phi0 = 0.5 * F.squaredNorm();
    double lambda = 1.0;
    bool accepted = false;
    while (lambda >= o.min_step) {
      xt = x + lambda * dx;
      if (st.eval(xt, Ft) && 0.5 * Ft.squaredNorm() <= (1.0 - 1e-4 * lambda) * phi0) {
        accepted = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!accepted) {
      why1 = "line search failed";
      break;
    }
    x.swap(xt);
  }
  if (why1.empty()) why1 = "too many iterations";
  p.begin_iteration(x);
  st.eval(x, F);
  return finish(false, why1 == "too many iterations" ? fmt::format("no convergence in {} iterations", it) : why1);
}

}  // namespace hsgsim::cfd
