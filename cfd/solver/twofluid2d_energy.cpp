//! \file cfd/solver/twofluid2d_energy.cpp
//! Stage 6 of TwoFluid2D::advance: the strain rates of the corrected solids velocities and the
//! new swirl (shear rate, production, div u), then Theta: the implicit transport equation
//! (cfd::assemble_energy) as an M-matrix with a positive right side, with the Johnson-Jackson
//! wall terms of cfd/models/wall/wall.hpp, or local equilibrium (twofluid2d.hpp).
#include "cfd/solver/twofluid2d_stages.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hsgsim::cfd::detail {

void solve_energy_stage(StepContext& C) {
  const Geo& G = C.G;
  const Grid2D& g = C.g;
  const Closures& cl = C.cl;
  const auto& B = C.B;
  const TwoFluidState& o = C.o;
  TwoFluidState& s = C.s;
  const std::vector<double>& a1 = s.alpha;  // alpha^{n+1}
  const std::vector<double>&us = s.us, &vs = s.vs;  // corrected by stage 5
  TwoFluidCache& W = C.W;
  StepReport& rep = C.rep;
  const std::vector<LocalState>& L = W.L;
  const std::vector<double>& K = W.K;
  const std::array<std::vector<double>, 4>& wmu_s = W.wmu_s;
  const double dt = C.dt, amax = C.amax, eps = C.eps, rs = C.rs;
  const int nx = C.nx, ny = C.ny, n = C.n;
  const std::size_t un = C.un, nf = C.nf;

  std::vector<double>&prod = W.prod, &divu = W.divu;
  prod.resize(un);
  divu.resize(un);
  {
    auto cu = [&](int i, int j) { return cell_velocity(g, us, vs, i, j)[0]; };
    auto cv = [&](int i, int j) { return cell_velocity(g, us, vs, i, j)[1]; };
    C.for_rows([&](int j) {  // (each cell's own values)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = G.c(i, j);
        const double r = g.xc(i);
        const double Srr = (us[G.ux(i + 1, j)] - us[G.ux(i, j)]) / g.dx(i);
        const double Szz = (vs[G.vy(i, j + 1)] - vs[G.vy(i, j)]) / g.dy(j);
        const double Stt = G.axi ? cu(i, j) / r : 0.0;
        const double fin_w = i == 0 ? C.wall_keep(0, j) : 0.0, fin_e = i == nx - 1 ? C.wall_keep(1, j) : 0.0;
        const double fin_s = j == 0 ? C.wall_keep(2, i) : 0.0, fin_n = j == ny - 1 ? C.wall_keep(3, i) : 0.0;
        const double dudz = C.across_y(cu, i, j, 0.0, 0.0, fin_s, fin_n);
        const double dvdr = C.across_x(cv, i, j, 0.0, 0.0, fin_w, fin_e);
        const double Srz = 0.5 * (dudz + dvdr);
        const StepContext::SwirlDerivatives dw = C.swirl_derivatives(s.ws, i, j);
        const double Srt = G.axi ? 0.5 * r * dw.radial : 0.5 * dw.radial, Szt = 0.5 * dw.axial;
        const double tr = Srr + Szz + Stt;
        const double SS = Srr * Srr + Szz * Szz + Stt * Stt + 2.0 * (Srz * Srz + Srt * Srt + Szt * Szt);
        const double dev = std::max(SS - tr * tr / 3.0, 0.0);
        s.shear[c] = std::sqrt(2.0 * dev);
        prod[c] = 2.0 * L[c].mu_production() * dev + L[c].bulk_viscosity * tr * tr;
        divu[c] = tr;
      }
    }, StepContext::kLightLoopCells);
  }
  if (cl.algebraic_temperature()) {
    for (std::size_t c = 0; c < un; ++c) s.theta[c] = cl.equilibrium_theta(a1[c] + eps, s.shear[c]) + 1e-12;
  } else {
    // the shared operator (cfd::assemble_energy, verified by the manufactured solution):
    // conduction, upwind convection with the solids fluxes of the alpha update, and here
    // the transient, production, -p div u, dissipation and drag terms per cell
    EnergyAssembly2D& ea = W.ea;
    ea.grid = &g;
    ea.kappa.resize(un);
    ea.diag.resize(un);
    ea.rhs.resize(un);
    const double c3 = 1.5 * rs;
    ea.convection.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) ea.convection[f] = c3 * (*C.flux_s)[f];  // the fluxes that carried alpha
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const auto uc = static_cast<std::size_t>(g.cell(i, j));
        const double V = g.volume(i, j), t0 = o.theta[uc];
        const double gam = L[uc].dissipation;
        const double pk = L[uc].p_kinetic;
        double diag = c3 * (a1[uc] + eps) * V / dt + V * (1.5 * gam / t0 + 3.0 * K[uc]);
        double src = c3 * (o.alpha[uc] + eps) * V * t0 / dt + V * (prod[uc] + 0.5 * gam);
        if (divu[uc] > 0.0) diag += V * pk * divu[uc] / t0;
        else src -= V * pk * divu[uc];
        ea.kappa[uc] = L[uc].conductivity;
        ea.diag[uc] = diag;
        ea.rhs[uc] = src;
      }
    // the revised Enskog theory's density-gradient heat flux (thesis Eq. 7.8), q_mu =
    // -mu_kappa grad(alpha), mu_kappa = rho_s d Theta^(3/2) M / alpha, zero unless the
    // conductivity has the term (garzo-dufty): written q_mu = -c grad(ln alpha), c = rho_s d
    // Theta^(3/2) M per cell at alpha^{n+1} + alpha_floor and the last Theta (where kappa is
    // taken), c_f the mean of the two cells (as kappa_f), grad(ln(alpha + alpha_floor)) across
    // the centres (finite where alpha -> 0), explicit; walls, the axis and the open top carry
    // none. The net inflow S of a cell goes to the right side where S > 0 and to the diagonal
    // as -S / Theta_old where S < 0 (Patankar): the system stays an M-matrix with a positive
    // right side, Theta > 0 (M < 0 near packing with a steep g0 only flips the sign of S).
    {
      const Conductivity& kap = cl.conductivity();
      const RadialDistribution& rad = cl.radial();
      std::vector<double>&muk = W.muk, &qmu = W.qmu;
      muk.resize(un);
      bool any = false;
      for (std::size_t c = 0; c < un; ++c) {
        const double a = a1[c] + eps, t0 = o.theta[c];
        const double M = kap.reduced_mu_kappa(a, L[c].g0, rad.derivative(a), C.mat.restitution);
        muk[c] = M != 0.0 ? rs * C.mat.diameter * t0 * std::sqrt(t0) * M : 0.0;
        any = any || M != 0.0;
      }
      if (any) {
        qmu.assign(un, 0.0);
        auto face = [&](std::size_t P, std::size_t N, double area, double dist) {
          const double F = 0.5 * (muk[P] + muk[N]) * (std::log(a1[N] + eps) - std::log(a1[P] + eps)) * area / dist;  // into P
          qmu[P] += F;
          qmu[N] -= F;
        };
        for (int j = 0; j < ny; ++j)
          for (int i = 1; i < nx; ++i) face(G.c(i - 1, j), G.c(i, j), g.area_x(i, j), g.xc(i) - g.xc(i - 1));
        for (int j = 1; j < ny; ++j)
          for (int i = 0; i < nx; ++i) face(G.c(i, j - 1), G.c(i, j), g.area_y(i, j), g.yc(j) - g.yc(j - 1));
        for (std::size_t c = 0; c < un; ++c) {
          if (qmu[c] > 0.0) ea.rhs[c] += qmu[c];
          else ea.diag[c] -= qmu[c] / o.theta[c];
        }
      }
    }
    // Johnson-Jackson walls: the slip work in, the wall dissipation out (linearised, implicit)
    for (int side = 0; side < 4; ++side) {
      const Boundary2D& b = B[static_cast<std::size_t>(side)];
      if (b.kind != BoundaryKind::wall || b.solids.kind != WallKind::johnson_jackson) continue;
      const int len = side < 2 ? ny : nx;
      for (int k = 0; k < len; ++k) {
        const Geo::WallFace wf = G.wall_face(side, k);
        const auto uc = G.c(wf.i, wf.j);
        const double area = wf.area;
        const double a = a1[uc] + eps, t0 = o.theta[uc];
        const double cw = jj_shear_coefficient(b.solids.specularity, a, rs, L[uc].g0, t0, amax);
        // slip: the swirl's wall shear stress over c (the series law); the in-plane slip's
        // work is not added
        const double mw = wmu_s[static_cast<std::size_t>(side)][static_cast<std::size_t>(k)];
        const double slip = mw * (C.wall_w(wf.x, wf.y) - s.ws[uc]) / wf.half / cw;
        const double sink = jj_dissipation_coefficient(b.solids.restitution, a, rs, L[uc].g0, amax);  // times Theta^(3/2)
        ea.rhs[uc] += area * (cw * slip * slip + 0.5 * sink * t0 * std::sqrt(t0));
        ea.diag[uc] += area * 1.5 * sink * std::sqrt(t0);
      }
    }
    const RowMatrix& A = assemble_energy(ea, W.energy, W.eb);
    Eigen::VectorXd& th = W.th;
    th = Eigen::Map<const Eigen::VectorXd>(o.theta.data(), n);
    const std::vector<GridBlock> cells{GridBlock{0, nx, ny, true}};  // pfmg: Theta by multigrid
    auto singular = [&] { return TwoFluidFailure(fmt::format("granular energy: singular system at t = {} s", o.time + dt)); };
    if (!solve_system(W.energy_solver, A, W.eb, th, rep, C.sp.velocity_solver, cells)) throw singular();
    // the M-matrix with a positive right side has a positive solution; an iterative solve to its
    // relative tolerance can still land a cell of tiny Theta at or below 0 (seen with AMG at the
    // implicit solids pressure's first steps, and with pfmg in the first steps from rest at 32k
    // cells): the solve goes on from there to a 1e4 times tighter tolerance, and where that is
    // still not positive the sparse LU solves it exactly (counted)
    if (th.minCoeff() <= 0.0 && C.sp.velocity_solver != LinearSolver::Method::ilu) {
      LinearSolver& ls = W.energy_solver;
      ls.tolerance = 1e-4 * C.sp.linear_tolerance;  // (TwoFluid2D::advance sets it back for the next step)
      if (!solve_system(ls, A, W.eb, th, rep, C.sp.velocity_solver, cells)) throw singular();
    }
    if (th.minCoeff() <= 0.0) {
      if (!W.energy_solver.solve_direct(A, W.eb, th)) throw singular();
      ++rep.direct_solves;
    }
    for (std::size_t c = 0; c < un; ++c) s.theta[c] = th(static_cast<Eigen::Index>(c));
  }
}

}  // namespace hsgsim::cfd::detail
