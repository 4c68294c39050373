#include "cfd/solver/momentum2d.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <fmt/format.h>

namespace hsgsim::cfd {

namespace {
// An affine form sum a_k x_k + c over the unknowns: one row's balance built with the same
// formulas as the residual, giving its matrix row. Its unknowns lie within one location of the
// row's own (i0, j0) in each component's grid (u: x-edges and rows, v: columns and y-edges), so
// each term is summed, in the order it comes, into one of 2 x 3 x 3 places: (component, j - j0,
// i - i0). The places come in the order of the unknowns' numbering (u before v, then by row, then
// by column), so a row's entries go out merged and sorted, each column once.
struct Lin {
  static constexpr int kPlaces = 18;
  int i0 = 0, j0 = 0;
  unsigned used = 0;  // a bit a place
  std::array<int, kPlaces> k{};
  std::array<double, kPlaces> a{};
  double c = 0.0;
  void reset(int i, int j) {
    i0 = i;
    j0 = j;
    used = 0;
    c = 0.0;
  }
  void push(bool is_u, int i, int j, int idx, double coef) {
    const int di = i - i0 + 1, dj = j - j0 + 1;
    if (di < 0 || di > 2 || dj < 0 || dj > 2) throw std::logic_error("momentum: a term beyond the row's neighbours");
    const int at = (is_u ? 0 : 9) + 3 * dj + di;
    const unsigned bit = 1u << at;
    if (used & bit) {
      a[static_cast<std::size_t>(at)] += coef;
    } else {
      used |= bit;
      k[static_cast<std::size_t>(at)] = idx;
      a[static_cast<std::size_t>(at)] = coef;
    }
  }
};
class Operator {
 public:
  //! with_terms false: only the boundary velocities (enough to map a solution to the faces)
  explicit Operator(const MomentumProblem2D& p, bool with_terms = true) : p_(p), g_(*p.grid), nx_(g_.nx()), ny_(g_.ny()) {
    axi_ = g_.geometry() == Geometry2D::axisymmetric;
    nu_ = (nx_ - 1) * ny_;
    nv_ = nx_ * (ny_ - 1);
    U_.assign(static_cast<std::size_t>((nx_ + 1) * ny_), 0.0);
    V_.assign(static_cast<std::size_t>(nx_ * (ny_ + 1)), 0.0);
    const auto& xf = g_.x_edges();
    const auto& yf = g_.y_edges();
    for (int j = 0; j < ny_; ++j) {  // boundary normal velocities
      U_[ui(0, j)] = axi_ && xf.front() == 0.0 ? 0.0 : p_.wall_u(xf.front(), g_.yc(j));
      U_[ui(nx_, j)] = p_.wall_u(xf.back(), g_.yc(j));
    }
    for (int i = 0; i < nx_; ++i) {
      V_[vi(i, 0)] = p_.wall_v(g_.xc(i), yf.front());
      V_[vi(i, ny_)] = p_.wall_v(g_.xc(i), yf.back());
    }
    if (with_terms) precompute();
  }
  [[nodiscard]] int unknowns() const { return nu_ + nv_; }
  [[nodiscard]] std::size_t ui(int i, int j) const { return static_cast<std::size_t>(j * (nx_ + 1) + i); }
  [[nodiscard]] std::size_t vi(int i, int j) const { return static_cast<std::size_t>(j * nx_ + i); }
  // unknown k <-> (u or v, i, j)
  void set(const Eigen::VectorXd& x) {
    for (int j = 0; j < ny_; ++j)
      for (int i = 1; i < nx_; ++i) U_[ui(i, j)] = x(j * (nx_ - 1) + (i - 1));
    for (int j = 1; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) V_[vi(i, j)] = x(nu_ + (j - 1) * nx_ + i);
  }
  void position(int k, bool& is_u, int& i, int& j) const {
    is_u = k < nu_;
    if (is_u) {
      j = k / (nx_ - 1);
      i = k % (nx_ - 1) + 1;
    } else {
      j = (k - nu_) / nx_ + 1;
      i = (k - nu_) % nx_;
    }
  }
  //! The unknown of component u (or v) at (i, j), -1 if that is not an interior location.
  [[nodiscard]] int index(bool is_u, int i, int j) const {
    if (is_u) return i >= 1 && i < nx_ && j >= 0 && j < ny_ ? j * (nx_ - 1) + (i - 1) : -1;
    return i >= 0 && i < nx_ && j >= 1 && j < ny_ ? nu_ + (j - 1) * nx_ + i : -1;
  }
  [[nodiscard]] const std::vector<double>& u() const { return U_; }
  [[nodiscard]] const std::vector<double>& v() const { return V_; }

  // The parts of the balance that do not depend on the velocities (computed once): the
  // corner viscosities, the wall velocities at the corners, and per row the pressure
  // gradient, source and the given force.
  void precompute() {
    const auto& xf = g_.x_edges();
    const auto& yf = g_.y_edges();
    const int nc = (nx_ + 1) * (ny_ + 1);
    muc_.assign(static_cast<std::size_t>(nc), 0.0);
    for (int j = 0; j <= ny_; ++j)
      for (int i = 0; i <= nx_; ++i) {
        double sum = 0.0;
        int k = 0;
        for (int a = i - 1; a <= i; ++a)
          for (int b = j - 1; b <= j; ++b)
            if (a >= 0 && a < nx_ && b >= 0 && b < ny_) {
              sum += p_.mu[static_cast<std::size_t>(g_.cell(a, b))];
              ++k;
            }
        muc_[static_cast<std::size_t>(j * (nx_ + 1) + i)] = sum / k;
      }
    auto ws_at = [&](int side, int k) {
      const auto& v = p_.wall_shear_at[static_cast<std::size_t>(side)];
      return v.empty() ? p_.wall_shear[static_cast<std::size_t>(side)] : v[static_cast<std::size_t>(k)];
    };
    wall_s_.resize(static_cast<std::size_t>(nx_) + 1);
    wall_n_.resize(static_cast<std::size_t>(nx_) + 1);
    for (int i = 0; i <= nx_; ++i) {
      const double x = xf[static_cast<std::size_t>(i)];
      wall_s_[static_cast<std::size_t>(i)] = {ws_at(2, i), p_.wall_u(x, yf.front())};
      wall_n_[static_cast<std::size_t>(i)] = {ws_at(3, i), p_.wall_u(x, yf.back())};
    }
    wall_w_.resize(static_cast<std::size_t>(ny_) + 1);
    wall_e_.resize(static_cast<std::size_t>(ny_) + 1);
    for (int j = 0; j <= ny_; ++j) {
      const double y = yf[static_cast<std::size_t>(j)];
      wall_w_[static_cast<std::size_t>(j)] = {ws_at(0, j), p_.wall_v(xf.front(), y)};
      wall_e_[static_cast<std::size_t>(j)] = {ws_at(1, j), p_.wall_v(xf.back(), y)};
    }
    auto c = [&](int i, int j) { return static_cast<std::size_t>(g_.cell(i, j)); };
    rhs_.assign(static_cast<std::size_t>(nu_ + nv_), 0.0);
    for (int j = 0; j < ny_; ++j)
      for (int i = 1; i < nx_; ++i) {
        const double xw = g_.xc(i - 1), xe = g_.xc(i), rf = xf[static_cast<std::size_t>(i)];
        const double Vol = g_.y_area_between(xw, xe) * g_.dy(j);
        const double body = -(p_.p[c(i, j)] - p_.p[c(i - 1, j)]) / (xe - xw) + p_.source_x(rf, g_.yc(j));
        double r = Vol * body;  // (the centrifugal force: add_centrifugal, after the assembly)
        if (!p_.force_u.empty()) r += p_.force_u[ui(i, j)];
        rhs_[static_cast<std::size_t>(j * (nx_ - 1) + (i - 1))] = r;
      }
    for (int j = 1; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const double ys = g_.yc(j - 1), yn = g_.yc(j);
        const double Vol = g_.area_y(i, j) * (yn - ys);
        double r = Vol * (-(p_.p[c(i, j)] - p_.p[c(i, j - 1)]) / (yn - ys) + p_.source_y(g_.xc(i), yf[static_cast<std::size_t>(j)]));
        if (!p_.force_v.empty()) r += p_.force_v[vi(i, j)];
        rhs_[static_cast<std::size_t>(nu_ + (j - 1) * nx_ + i)] = r;
      }
  }

  void residual(Eigen::VectorXd& R) const {
    R.resize(unknowns());
    const auto& xf = g_.x_edges();
    const auto& yf = g_.y_edges();
    const double pi = std::numbers::pi, depth = g_.depth();
    auto c = [&](int i, int j) { return static_cast<std::size_t>(g_.cell(i, j)); };
    auto U = [&](int i, int j) { return U_[ui(i, j)]; };
    auto V = [&](int i, int j) { return V_[vi(i, j)]; };
    // per cell: the divergence and the normal stresses
    dv_.resize(static_cast<std::size_t>(nx_ * ny_));
    sxx_.resize(dv_.size());
    syy_.resize(dv_.size());
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const double dx = xf[static_cast<std::size_t>(i) + 1] - xf[static_cast<std::size_t>(i)];
        const double dy = yf[static_cast<std::size_t>(j) + 1] - yf[static_cast<std::size_t>(j)];
        const double du = axi_ ? (xf[static_cast<std::size_t>(i) + 1] * U(i + 1, j) - xf[static_cast<std::size_t>(i)] * U(i, j)) / (g_.xc(i) * dx)
                               : (U(i + 1, j) - U(i, j)) / dx;
        const double d = du + (V(i, j + 1) - V(i, j)) / dy;
        const double m = p_.mu[c(i, j)], l = p_.lambda[c(i, j)];
        dv_[c(i, j)] = d;
        sxx_[c(i, j)] = 2.0 * m * (U(i + 1, j) - U(i, j)) / dx + (l - 2.0 * m / 3.0) * d;
        syy_[c(i, j)] = 2.0 * m * (V(i, j + 1) - V(i, j)) / dy + (l - 2.0 * m / 3.0) * d;
      }
    // shear stress at the corners (x-edge i, y-edge j); walls: half a cell to the wall value
    sxy_.resize(muc_.size());
    for (int j = 0; j <= ny_; ++j)
      for (int i = 0; i <= nx_; ++i) {
        double dudy;
        if (j == 0) dudy = wall_s_[static_cast<std::size_t>(i)][0] * (U(i, 0) - wall_s_[static_cast<std::size_t>(i)][1]) / (g_.yc(0) - yf.front());
        else if (j == ny_) dudy = wall_n_[static_cast<std::size_t>(i)][0] * (wall_n_[static_cast<std::size_t>(i)][1] - U(i, ny_ - 1)) / (yf.back() - g_.yc(ny_ - 1));
        else dudy = (U(i, j) - U(i, j - 1)) / (g_.yc(j) - g_.yc(j - 1));
        double dvdx;
        if (i == 0) dvdx = wall_w_[static_cast<std::size_t>(j)][0] * (V(0, j) - wall_w_[static_cast<std::size_t>(j)][1]) / (g_.xc(0) - xf.front());
        else if (i == nx_) dvdx = wall_e_[static_cast<std::size_t>(j)][0] * (wall_e_[static_cast<std::size_t>(j)][1] - V(nx_ - 1, j)) / (xf.back() - g_.xc(nx_ - 1));
        else dvdx = (V(i, j) - V(i - 1, j)) / (g_.xc(i) - g_.xc(i - 1));
        const auto k = static_cast<std::size_t>(j * (nx_ + 1) + i);
        sxy_[k] = muc_[k] * (dudy + dvdx);
      }
    auto shear = [&](int i, int j) { return sxy_[static_cast<std::size_t>(j * (nx_ + 1) + i)]; };
    auto area_r = [&](double r, double dz) { return axi_ ? 2.0 * pi * r * dz : dz * depth; };
    auto area_z = [&](double r0, double r1) { return axi_ ? pi * (r1 * r1 - r0 * r0) : (r1 - r0) * depth; };
    // u control volumes: x-edge i, row j
    for (int j = 0; j < ny_; ++j)
      for (int i = 1; i < nx_; ++i) {
        const double xw = g_.xc(i - 1), xe = g_.xc(i), rf = xf[static_cast<std::size_t>(i)];
        const double dy = yf[static_cast<std::size_t>(j) + 1] - yf[static_cast<std::size_t>(j)];
        const double Az = area_z(xw, xe), Vol = Az * dy;
        double r = sxx_[c(i, j)] * area_r(xe, dy) - sxx_[c(i - 1, j)] * area_r(xw, dy) + shear(i, j + 1) * Az - shear(i, j) * Az;
        if (axi_) {
          const double m = 0.5 * (p_.mu[c(i - 1, j)] + p_.mu[c(i, j)]), l = 0.5 * (p_.lambda[c(i - 1, j)] + p_.lambda[c(i, j)]);
          const double dv = 0.5 * (dv_[c(i - 1, j)] + dv_[c(i, j)]);
          r -= Vol * (2.0 * m * U(i, j) / rf + (l - 2.0 * m / 3.0) * dv) / rf;  // hoop stress
        }
        const auto k = static_cast<std::size_t>(j * (nx_ - 1) + (i - 1));
        r += rhs_[k];
        if (!p_.diag_u.empty()) r -= p_.diag_u[ui(i, j)] * U(i, j);
        R(static_cast<Eigen::Index>(k)) = r;
      }
    // v control volumes: y-edge j, column i
    for (int j = 1; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const double ys = g_.yc(j - 1), yn = g_.yc(j);
        const double x0 = xf[static_cast<std::size_t>(i)], x1 = xf[static_cast<std::size_t>(i) + 1];
        const double Az = area_z(x0, x1);
        double r = syy_[c(i, j)] * Az - syy_[c(i, j - 1)] * Az + shear(i + 1, j) * area_r(x1, yn - ys) - shear(i, j) * area_r(x0, yn - ys);
        const auto k = static_cast<std::size_t>(nu_ + (j - 1) * nx_ + i);
        r += rhs_[k];
        if (!p_.diag_v.empty()) r -= p_.diag_v[vi(i, j)] * V(i, j);
        R(static_cast<Eigen::Index>(k)) = r;
      }
  }

  // The matrix rows and right side (A x = b): the residual's formulas, each term added to
  // the row being built with its factor (no temporaries).
  // sink(row, column, value) takes each entry of a row once, the row's columns ascending (Lin).
  template <class Sink> void linear_rows(Sink&& sink, Eigen::VectorXd& b) const {
    const auto& xf = g_.x_edges();
    const auto& yf = g_.y_edges();
    const double pi = std::numbers::pi, depth = g_.depth();
    auto c = [&](int i, int j) { return static_cast<std::size_t>(g_.cell(i, j)); };
    Lin r;  // the row being built
    auto addU = [&](int i, int j, double f) {
      const int k = index(true, i, j);
      if (k >= 0) r.push(true, i, j, k, f);
      else r.c += f * U_[ui(i, j)];
    };
    auto addV = [&](int i, int j, double f) {
      const int k = index(false, i, j);
      if (k >= 0) r.push(false, i, j, k, f);
      else r.c += f * V_[vi(i, j)];
    };
    auto addDiv = [&](int i, int j, double f) {
      const double dx = xf[static_cast<std::size_t>(i) + 1] - xf[static_cast<std::size_t>(i)];
      const double dy = yf[static_cast<std::size_t>(j) + 1] - yf[static_cast<std::size_t>(j)];
      if (axi_) {
        const double q = f / (g_.xc(i) * dx);
        addU(i + 1, j, q * xf[static_cast<std::size_t>(i) + 1]);
        addU(i, j, -q * xf[static_cast<std::size_t>(i)]);
      } else {
        addU(i + 1, j, f / dx);
        addU(i, j, -f / dx);
      }
      addV(i, j + 1, f / dy);
      addV(i, j, -f / dy);
    };
    auto addSxx = [&](int i, int j, double f) {
      const double dx = xf[static_cast<std::size_t>(i) + 1] - xf[static_cast<std::size_t>(i)];
      const double m = p_.mu[c(i, j)], l = p_.lambda[c(i, j)];
      addU(i + 1, j, f * 2.0 * m / dx);
      addU(i, j, -f * 2.0 * m / dx);
      addDiv(i, j, f * (l - 2.0 * m / 3.0));
    };
    auto addSyy = [&](int i, int j, double f) {
      const double dy = yf[static_cast<std::size_t>(j) + 1] - yf[static_cast<std::size_t>(j)];
      const double m = p_.mu[c(i, j)], l = p_.lambda[c(i, j)];
      addV(i, j + 1, f * 2.0 * m / dy);
      addV(i, j, -f * 2.0 * m / dy);
      addDiv(i, j, f * (l - 2.0 * m / 3.0));
    };
    auto addShear = [&](int i, int j, double f) {
      f *= muc_[static_cast<std::size_t>(j * (nx_ + 1) + i)];
      if (j == 0) {
        const double q = f * wall_s_[static_cast<std::size_t>(i)][0] / (g_.yc(0) - yf.front());
        addU(i, 0, q);
        r.c -= q * wall_s_[static_cast<std::size_t>(i)][1];
      } else if (j == ny_) {
        const double q = f * wall_n_[static_cast<std::size_t>(i)][0] / (yf.back() - g_.yc(ny_ - 1));
        r.c += q * wall_n_[static_cast<std::size_t>(i)][1];
        addU(i, ny_ - 1, -q);
      } else {
        const double q = f / (g_.yc(j) - g_.yc(j - 1));
        addU(i, j, q);
        addU(i, j - 1, -q);
      }
      if (i == 0) {
        const double q = f * wall_w_[static_cast<std::size_t>(j)][0] / (g_.xc(0) - xf.front());
        addV(0, j, q);
        r.c -= q * wall_w_[static_cast<std::size_t>(j)][1];
      } else if (i == nx_) {
        const double q = f * wall_e_[static_cast<std::size_t>(j)][0] / (xf.back() - g_.xc(nx_ - 1));
        r.c += q * wall_e_[static_cast<std::size_t>(j)][1];
        addV(nx_ - 1, j, -q);
      } else {
        const double q = f / (g_.xc(i) - g_.xc(i - 1));
        addV(i, j, q);
        addV(i - 1, j, -q);
      }
    };
    auto area_r = [&](double rr, double dz) { return axi_ ? 2.0 * pi * rr * dz : dz * depth; };
    auto area_z = [&](double r0, double r1) { return axi_ ? pi * (r1 * r1 - r0 * r0) : (r1 - r0) * depth; };
    b.resize(unknowns());
    auto emit = [&](int row) {
      for (unsigned m = r.used; m != 0; m &= m - 1) {  // the places used, in order
        const auto at = static_cast<std::size_t>(std::countr_zero(m));
        sink(row, r.k[at], r.a[at]);
      }
      b(row) = -r.c;
    };
    for (int j = 0; j < ny_; ++j)
      for (int i = 1; i < nx_; ++i) {
        const double xw = g_.xc(i - 1), xe = g_.xc(i), rf = xf[static_cast<std::size_t>(i)];
        const double dy = yf[static_cast<std::size_t>(j) + 1] - yf[static_cast<std::size_t>(j)];
        const double Az = area_z(xw, xe), Vol = Az * dy;
        r.reset(i, j);
        addSxx(i, j, area_r(xe, dy));
        addSxx(i - 1, j, -area_r(xw, dy));
        addShear(i, j + 1, Az);
        addShear(i, j, -Az);
        if (axi_) {  // hoop stress
          const double m = 0.5 * (p_.mu[c(i - 1, j)] + p_.mu[c(i, j)]), l = 0.5 * (p_.lambda[c(i - 1, j)] + p_.lambda[c(i, j)]);
          addU(i, j, -(Vol / rf) * 2.0 * m / rf);
          addDiv(i - 1, j, -(Vol / rf) * 0.5 * (l - 2.0 * m / 3.0));
          addDiv(i, j, -(Vol / rf) * 0.5 * (l - 2.0 * m / 3.0));
        }
        const int k = j * (nx_ - 1) + (i - 1);
        r.c += rhs_[static_cast<std::size_t>(k)];
        if (!p_.diag_u.empty()) r.push(true, i, j, k, -p_.diag_u[ui(i, j)]);
        emit(k);
      }
    for (int j = 1; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const double ys = g_.yc(j - 1), yn = g_.yc(j);
        const double x0 = xf[static_cast<std::size_t>(i)], x1 = xf[static_cast<std::size_t>(i) + 1];
        const double Az = area_z(x0, x1);
        r.reset(i, j);
        addSyy(i, j, Az);
        addSyy(i, j - 1, -Az);
        addShear(i + 1, j, area_r(x1, yn - ys));
        addShear(i, j, -area_r(x0, yn - ys));
        const int k = nu_ + (j - 1) * nx_ + i;
        r.c += rhs_[static_cast<std::size_t>(k)];
        if (!p_.diag_v.empty()) r.push(false, i, j, k, -p_.diag_v[vi(i, j)]);
        emit(k);
      }
  }

 private:
  const MomentumProblem2D& p_;
  const Grid2D& g_;
  int nx_, ny_, nu_ = 0, nv_ = 0;
  bool axi_ = false;
  std::vector<double> U_, V_;
  std::vector<double> muc_, rhs_;
  std::vector<std::array<double, 2>> wall_s_, wall_n_, wall_w_, wall_e_;  // (fraction kept, wall velocity) per corner
  mutable std::vector<double> dv_, sxx_, syy_, sxy_;
};
}  // namespace

namespace {
void check(const MomentumProblem2D& p) {
  if (!p.grid || !p.source_x || !p.source_y || !p.wall_u || !p.wall_v)
    throw std::invalid_argument("momentum: grid, sources and wall velocities are required");
  const Grid2D& g = *p.grid;
  const auto n = static_cast<std::size_t>(g.cells());
  if (p.mu.size() != n || p.lambda.size() != n || p.p.size() != n || (!p.centrifugal.empty() && p.centrifugal.size() != n))
    throw std::invalid_argument(fmt::format("momentum: {} cells but mu {}, lambda {}, p {}, centrifugal {}", n, p.mu.size(),
                                            p.lambda.size(), p.p.size(), p.centrifugal.size()));
  const auto nu = static_cast<std::size_t>((g.nx() + 1) * g.ny()), nv = static_cast<std::size_t>(g.nx() * (g.ny() + 1));
  for (const auto* v : {&p.diag_u, &p.force_u})
    if (!v->empty() && v->size() != nu) throw std::invalid_argument(fmt::format("momentum: {} u locations but {} terms", nu, v->size()));
  for (const auto* v : {&p.diag_v, &p.force_v})
    if (!v->empty() && v->size() != nv) throw std::invalid_argument(fmt::format("momentum: {} v locations but {} terms", nv, v->size()));
  for (int side = 0; side < 4; ++side) {
    const auto& v = p.wall_shear_at[static_cast<std::size_t>(side)];
    const std::size_t want = static_cast<std::size_t>(side < 2 ? g.ny() + 1 : g.nx() + 1);
    if (!v.empty() && v.size() != want)
      throw std::invalid_argument(fmt::format("momentum: side {} has {} wall shear fractions, not {}", side, v.size(), want));
  }
  for (std::size_t c = 0; c < n; ++c)
    if (!(p.mu[c] > 0.0) || !std::isfinite(p.mu[c]) || !std::isfinite(p.lambda[c]) || !std::isfinite(p.p[c]))
      throw std::invalid_argument(fmt::format("momentum: mu = {} Pa s, lambda = {}, p = {} in cell {}; allowed: mu > 0, all finite",
                                              p.mu[c], p.lambda[c], p.p[c], c));
  if (g.nx() < 2 || g.ny() < 2) throw std::invalid_argument("momentum: the grid needs at least 2 x 2 cells");
}
}  // namespace

void add_centrifugal(const Grid2D& g, const std::vector<double>& centrifugal, Eigen::VectorXd& b) {
  const int nx = g.nx(), ny = g.ny();
  if (centrifugal.size() != static_cast<std::size_t>(g.cells()) || b.size() < (nx - 1) * ny)
    throw std::invalid_argument(fmt::format("momentum: {} centrifugal values for {} cells, or a right side of {} for {} u rows", centrifugal.size(),
                                            g.cells(), b.size(), (nx - 1) * ny));
  auto f = [&](int i, int j) { return centrifugal[static_cast<std::size_t>(g.cell(i, j))]; };
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i)  // a force: it leaves A x = b's right side
      b(j * (nx - 1) + i - 1) -= g.y_area_between(g.xc(i - 1), g.xc(i)) * g.dy(j) * (0.5 * (f(i - 1, j) + f(i, j)));
}

namespace {
void add_centrifugal(const MomentumProblem2D& p, Eigen::VectorXd& b) {
  if (p.grid->geometry() == Geometry2D::axisymmetric && !p.centrifugal.empty()) add_centrifugal(*p.grid, p.centrifugal, b);
}
}  // namespace

MomentumSystem assemble_momentum(const MomentumProblem2D& p) {
  check(p);
  Operator op(p);
  std::vector<Eigen::Triplet<double>> T;
  T.reserve(static_cast<std::size_t>(op.unknowns()) * 24);
  MomentumSystem s;
  op.linear_rows([&T](int r, int c, double v) { T.emplace_back(r, c, v); }, s.b);
  add_centrifugal(p, s.b);
  s.A.resize(op.unknowns(), op.unknowns());
  s.A.setFromTriplets(T.begin(), T.end());
  return s;
}

const SparsityCache::Matrix& assemble_momentum(const MomentumProblem2D& p, SparsityCache& cache, Eigen::VectorXd& b) {
  check(p);
  Operator op(p);
  const SparsityCache::Matrix& A =
      cache.assemble(op.unknowns(), [&](SparsityCache& sink) { op.linear_rows([&sink](int r, int c, double v) { sink.add(r, c, v); }, b); });
  add_centrifugal(p, b);
  return A;
}

MomentumSystem assemble_momentum_by_differences(const MomentumProblem2D& p) {
  check(p);
  Operator op(p);
  const int N = op.unknowns();
  // The residual is affine in the velocities, R(x) = A x + R(0): A by differences with a unit
  // step (exact for an affine map), coloured (i mod 3, j mod 3) per component, each
  // unknown's rows lying within one cell of it.
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(N), R0, Rp;
  op.set(x0);
  op.residual(R0);
  std::vector<Eigen::Triplet<double>> T;
  T.reserve(static_cast<std::size_t>(N) * 16);
  for (int comp = 0; comp < 2; ++comp)
    for (int ci = 0; ci < 3; ++ci)
      for (int cj = 0; cj < 3; ++cj) {
        Eigen::VectorXd x = x0;
        std::vector<int> picked;
        for (int k = 0; k < N; ++k) {
          bool is_u;
          int i, j;
          op.position(k, is_u, i, j);
          if (is_u == (comp == 0) && i % 3 == ci && j % 3 == cj) {
            x(k) = 1.0;
            picked.push_back(k);
          }
        }
        if (picked.empty()) continue;
        op.set(x);
        op.residual(Rp);
        // attribute each changed row to the picked unknown within one cell of it: the one
        // with index offsets in {-1, 0, 1} and the colour's residues (unique, colours 3 apart)
        auto near = [](int r, int c) {
          const int d = ((c - r) % 3 + 3) % 3;
          return r + (d == 2 ? -1 : d);
        };
        for (int row = 0; row < N; ++row) {
          const double d = Rp(row) - R0(row);
          if (d == 0.0) continue;
          bool ru;
          int ri, rj;
          op.position(row, ru, ri, rj);
          const int k = op.index(comp == 0, near(ri, ci), near(rj, cj));
          if (k >= 0) T.emplace_back(row, k, d);
        }
      }
  MomentumSystem s;
  s.A.resize(N, N);
  s.A.setFromTriplets(T.begin(), T.end());
  s.b = -R0;
  add_centrifugal(p, s.b);
  return s;
}

MomentumSolution momentum_velocities(const MomentumProblem2D& p, const Eigen::VectorXd& x) {
  MomentumSolution s;
  momentum_velocities(p, x, s);
  return s;
}

void momentum_velocities(const MomentumProblem2D& p, const Eigen::VectorXd& x, MomentumSolution& out) {
  Operator op(p, false);
  op.set(x);
  out.u = op.u();
  out.v = op.v();
}

MomentumSolution solve_momentum(const MomentumProblem2D& p) {
  const MomentumSystem s = assemble_momentum(p);
  const Eigen::SparseMatrix<double> A = s.A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  if (lu.info() != Eigen::Success) throw std::runtime_error("momentum: singular system");
  return momentum_velocities(p, lu.solve(s.b));
}

}  // namespace hsgsim::cfd
