#include "pipeline/run/study.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "pipeline/case/schema.hpp"
#include "pipeline/io/atomic.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/run/batch.hpp"
#include "pipeline/run/check.hpp"
#include "pipeline/run/stop.hpp"
#include "pipeline/run/sweep.hpp"

namespace hsgsim::pipeline {

namespace fs = std::filesystem;

Richardson richardson(double f1, double f2, double f3, double r21, double r32) {
  Richardson R;
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (!(r21 > 1.0) || !(r32 > 1.0)) {
    R.why = "refinement ratios must exceed 1";
    return R;
  }
  if (e21 == 0.0 || e32 == 0.0) {
    R.why = "two runs agree exactly: no observed order";
    return R;
  }
  const double q32 = e32 / e21, s = q32 > 0 ? 1.0 : -1.0;
  R.oscillatory = s < 0;
  double p = std::abs(std::log(std::abs(q32))) / std::log(r21), last = -1.0;
  for (int it = 0; it < 100 && std::abs(p - last) > 1e-12 * std::max(1.0, std::abs(p)); ++it) {
    last = p;
    const double qa = std::pow(r21, p) - s, qb = std::pow(r32, p) - s;
    if (!(qa > 0.0 && qb > 0.0)) break;
    p = std::abs(std::log(std::abs(q32)) + std::log(qa / qb)) / std::log(r21);
  }
  if (!std::isfinite(p) || !(p > 0.0)) {
    R.why = "no positive observed order";
    return R;
  }
  R.ok = true;
  R.order = p;
  const double rp = std::pow(r21, p);
  R.extrapolated = (rp * f1 - f2) / (rp - 1.0);
  R.gci_fine = 1.25 * std::abs(e21 / f1) / (rp - 1.0);
  return R;
}

int run_study(const StudyOptions& s, const RunOptions& opt) {
  if (s.ladders.empty()) throw InputError("--ladder: none given; allowed: KEY=v1,v2,... (repeatable, zipped)");
  struct Ladder {
    Varied v;
    const KeySpec* spec = nullptr;
    bool count = false;
  };
  std::vector<Ladder> lads;
  for (const auto& text : s.ladders) {
    Ladder l;
    l.v = parse_vary(text);
    l.spec = find_key(l.v.key);
    l.count = l.spec->type == KeyType::integer;
    if (!l.count && l.spec->type != KeyType::real && l.spec->type != KeyType::quantity)
      throw InputError(fmt::format("--ladder {}: a {} key; allowed: a number (an integer count such as cfd.mesh.cells, or a tolerance or step such as pbm.solver.rtol)",
                                   l.v.key, l.spec->type == KeyType::string ? "string" : "non-numeric"));
    if (l.v.values.size() < 2) throw InputError(fmt::format("--ladder {}: one value; allowed: two or more (three for an observed order)", l.v.key));
    for (const auto& o : lads) {
      if (o.v.key == l.v.key) throw InputError(fmt::format("--ladder {}: the key is given twice", l.v.key));
      if (o.v.values.size() != l.v.values.size())
        throw InputError(fmt::format("--ladder {}: {} values, --ladder {} has {}; allowed: ladders of equal length (they are zipped)", l.v.key, l.v.values.size(),
                                     o.v.key, o.v.values.size()));
    }
    lads.push_back(std::move(l));
  }
  std::string label;  // the keys, as the summary names the setting
  for (const auto& l : lads) label += (label.empty() ? "" : " x ") + l.v.key;
  if (!(s.target > 0.0 && s.target < 1.0)) throw InputError(fmt::format("--target {:g}; allowed: 0 < target < 1 (a relative error)", s.target));
  struct Rung {
    std::string si;
    double h = 1.0;
    std::vector<std::string> sets;
  };
  const Case base = Case::from_file(s.case_file);  // read once; each run is it with its overrides
  std::vector<Rung> rungs;
  for (std::size_t i = 0; i < lads[0].v.values.size(); ++i) {
    Rung r;
    r.sets = s.sets;
    for (const auto& l : lads) r.sets.push_back(l.v.key + "=" + l.v.values[i]);
    const Case c = Case::from_string(base.text(), base.source(), r.sets);
    if (s.only_cfd && !c.has("cfd")) throw InputError(fmt::format("{}: --only cfd needs a [cfd] table", c.source()));
    check_case(c, true, !s.only_cfd);
    for (const auto& l : lads) {
      const std::string& key = l.v.key;
      const double x = l.count ? static_cast<double>(c.integer(key)) : l.spec->type == KeyType::real ? c.real(key) : c.quantity(key);
      if (&l == &lads.front() && !(x > 0.0)) throw InputError(fmt::format("--ladder {}: {} = {:g}; allowed: > 0 (the resolution)", key, key, x));
      r.si += (r.si.empty() ? "" : "x") + (l.count ? fmt::format("{}", c.integer(key)) : fmt::format("{:.9g}", x));
      if (&l == &lads.front()) r.h = l.count ? 1.0 / x : x;  // the first ladder's resolution; the others follow it
    }
    rungs.push_back(std::move(r));
  }
  std::sort(rungs.begin(), rungs.end(), [](const Rung& a, const Rung& b) { return a.h > b.h; });  // coarse -> fine
  for (std::size_t k = 1; k < rungs.size(); ++k)
    if (std::abs(rungs[k].h - rungs[k - 1].h) <= 1e-12 * rungs[k].h)
      throw InputError(fmt::format("--ladder {}: the setting {} is given twice", label, rungs[k].si));

  const fs::path dir(opt.out_dir);
  const std::string case_abs = fs::absolute(s.case_file).string();
  std::vector<BatchCase> batch;
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    // the runs without their plots, so that a run's wall time is its computation's
    BatchCase b{{s.only_cfd ? "cfd" : "run", case_abs, "--out", (dir / "runs" / fmt::format("{}", k + 1)).string(), "-q"}, (dir / "runs" / fmt::format("{}", k + 1)).string(),
                {"HSGSIM_PLOTS=off"}};
    for (const auto& x : rungs[k].sets) {
      b.args.emplace_back("--set");
      b.args.push_back(x);
    }
    batch.push_back(std::move(b));
  }
  if (!opt.quiet)
    std::printf("hsgsim: study of %s over %zu settings of %s (coarse to fine), %d at a time; outputs in %s\n", case_abs.c_str(), rungs.size(),
                label.c_str(), s.jobs, opt.out_dir.c_str());
  const std::vector<BatchResult> res = run_batch(batch, s.jobs, [&](std::size_t k, const BatchResult& r) {
    if (!opt.quiet) {
      std::printf("hsgsim: %s = %s: %s (%.2f s, %.0f MB)\n", label.c_str(), rungs[k].si.c_str(), read_case_status(batch[k].dir).status.c_str(),
                  r.wall_s, r.peak_rss_mb);
      std::fflush(stdout);
    }
  });
  std::vector<CaseOutputs> outs;
  for (const auto& b : batch) outs.push_back(read_case_outputs(b.dir));

  // the quantities every complete run has
  struct Q {
    const char* name;
    std::string CaseOutputs::*field;
  };
  const Q qs[] = {{"torque_N_m", &CaseOutputs::torque}, {"d50_end_m", &CaseOutputs::d50_end}, {"mean_beta0_m2_5_s", &CaseOutputs::mean_beta0},
                  {"surface_velocity_m_s", &CaseOutputs::surface_velocity}};
  std::string t = "setting,quantity,value,error,observed_order,gci,wall_s,peak_rss_MB,reference\n";
  std::string summary;
  const std::size_t n = rungs.size();
  for (const Q& q : qs) {
    std::vector<double> f(n, NAN);
    bool all = true;
    for (std::size_t k = 0; k < n; ++k) {
      const std::string& v = outs[k].*q.field;
      if (outs[k].status != "complete" || v.empty()) {
        all = false;
        continue;
      }
      f[k] = std::stod(v);
    }
    if (std::none_of(f.begin(), f.end(), [](double x) { return std::isfinite(x); })) continue;
    // reference: analytic, Richardson from the three finest, or the finest run
    std::string ref = "finest";
    double fref = f[n - 1];
    Richardson R;
    if (n >= 3 && std::isfinite(f[n - 1]) && std::isfinite(f[n - 2]) && std::isfinite(f[n - 3]))
      R = richardson(f[n - 1], f[n - 2], f[n - 3], rungs[n - 2].h / rungs[n - 1].h, rungs[n - 3].h / rungs[n - 2].h);
    if (q.field == &CaseOutputs::surface_velocity && !outs[n - 1].bagnold_surface_velocity.empty()) {
      ref = "analytic (Bagnold)";
      fref = std::stod(outs[n - 1].bagnold_surface_velocity);
    } else if (R.ok) {
      ref = "richardson";
      fref = R.extrapolated;
    }
    if (!all) ref += " (some runs failed)";
    std::string best;
    double best_wall = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(f[k])) {
        t += fmt::format("{},{},,,,,{:.3f},{:.1f},{}\n", rungs[k].si, q.name, res[k].wall_s, res[k].peak_rss_mb, csv_field(outs[k].status));
        continue;
      }
      const double err = std::abs(f[k] - fref) / std::abs(fref);
      std::string gci;
      if (k + 1 < n && std::isfinite(f[k + 1]) && R.ok) {
        const double rp = std::pow(rungs[k].h / rungs[k + 1].h, R.order);
        gci = fmt::format("{:.4g}", 1.25 * std::abs((f[k + 1] - f[k]) / f[k + 1]) / (rp - 1.0));
      }
      t += fmt::format("{},{},{:.9g},{:.4g},{},{},{:.3f},{:.1f},{}\n", rungs[k].si, q.name, f[k], err, R.ok ? fmt::format("{:.4g}", R.order) : "",
                       gci, res[k].wall_s, res[k].peak_rss_mb, csv_field(ref));
      if (err <= s.target && res[k].wall_s < best_wall) best_wall = res[k].wall_s, best = rungs[k].si;
    }
    summary += fmt::format("hsgsim: {}: reference {} = {:.9g}{}; cheapest within {:g}: {}\n", q.name, ref, fref,
                           R.ok ? fmt::format(", observed order {:.3g}{}, GCI of the finest pair {:.3g}", R.order, R.oscillatory ? " (oscillatory)" : "", R.gci_fine)
                                : (n >= 3 ? fmt::format(" (no observed order: {})", R.why) : std::string()),
                           s.target, best.empty() ? "none" : fmt::format("{} = {} ({:.2f} s)", label, best, best_wall));
  }
  write_text_atomically(dir / "study.csv", t);
  (void)run_plot("plot_study.py", {(dir / "study.csv").string()}, {(dir / "study_pareto.png").string()}, opt.quiet);
  if (!opt.quiet) std::fputs(summary.c_str(), stdout);
  return stop_requested() ? 130 : 0;
}

}  // namespace hsgsim::pipeline
