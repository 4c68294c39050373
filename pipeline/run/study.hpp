#pragma once
//! \file pipeline/run/study.hpp
//! `hsgsim study CASE --ladder KEY=v1,v2,... [--ladder ...] [--only cfd] [--target REL] [-j N] --out DIR`: speed against
//! accuracy. The case runs once per value of KEY (a `hsgsim run` of the same executable, by
//! argument vector, under DIR/runs/<k>/), each quantity of interest is measured against an
//! analytic value where the scene has one (the inclined plane's surface velocity: Bagnold),
//! else against the Richardson extrapolation of the three finest runs (Celik et al. 2008,
//! J. Fluids Eng. 130, 078001: observed order by their fixed-point iteration, the grid
//! convergence index GCI = 1.25 |e_a| / (r^p - 1)), else against the finest run; with each
//! run's wall time and peak memory (the runs make no plots, HSGSIM_PLOTS=off, so that the time
//! is the computation's and hsgsim's start).
//!
//! Resolution: a ladder of an integer key (cells, sections, compartments) refines as its
//! value grows, h = 1/value; of a real or quantity key (rtol, dt_max) as it falls, h = value.
//! Several --ladder options are zipped (equal lengths: a 2D mesh refined in both directions,
//! `--ladder cfd.mesh.cells_r=8,16,32 --ladder cfd.mesh.cells_z=24,48,96`; PBM sections with
//! the ratio that keeps the range), h the first ladder's and the others following it, the
//! setting written as the values joined by 'x'. `--only cfd` runs just the flow of each setting (`hsgsim cfd`).
//!
//! DIR/study.csv: `setting, quantity, value, error, observed_order, gci, wall_s, peak_rss_MB,
//! reference` (setting in SI; error relative; observed_order and reference the quantity's; gci
//! of the pair (this run, the next finer)); DIR/study_pareto.png (error against wall time);
//! the cheapest setting within --target (relative error, default 0.01) printed per quantity.
#include <cmath>
#include <string>
#include <vector>

#include "pipeline/run/run_pbm.hpp"

namespace hsgsim::pipeline {

struct StudyOptions {
  std::string case_file;
  std::vector<std::string> ladders;  //!< "KEY=v1,v2,...", zipped
  bool only_cfd = false;
  std::vector<std::string> sets;
  double target = 0.01;          //!< relative error
  int jobs = 1;
};

struct Richardson {
  bool ok = false;
  std::string why;               //!< when not ok
  double order = NAN;            //!< observed order p
  double extrapolated = NAN;     //!< f_ext
  double gci_fine = NAN;         //!< GCI of the two finest [relative]
  bool oscillatory = false;      //!< the differences change sign
};
//! Celik et al. 2008 from three solutions, f1 the finest, with refinement ratios r21 = h2/h1,
//! r32 = h3/h2 (> 1).
[[nodiscard]] Richardson richardson(double f1, double f2, double f3, double r21, double r32);

int run_study(const StudyOptions& s, const RunOptions& opt);

}  // namespace hsgsim::pipeline
