#include "pipeline/run/run_pbm.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "pipeline/default_case.hpp"
#include "pipeline/io/pbm_output.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/report/progress.hpp"
#include "pipeline/run/stop.hpp"

namespace hsgsim::pipeline {

const std::string& default_case_text() {
  static const std::string t(kDefaultCase);
  return t;
}

const std::string& default_process_text() {
  static const std::string t(kDefaultProcess);
  return t;
}

PbmSetup pbm_setup_checked(const Case& c, const compartments::Network* network) {
  if (!c.has("process") && !c.has("pbm.time.end"))
    throw InputError(fmt::format("{}: pbm.time.end is missing; the end of the simulated granulation, e.g. [pbm.time] end = \"10 min\" "
                                 "(or give [[process.stages]], whose durations set it)", c.source()));
  PbmSetup s = pbm_setup(c, network);
  try {
    (void)pbm::make_model(s.spec);  // grids and mechanisms validate their physical ranges
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", c.source(), e.what()));
  } catch (const std::domain_error& e) {
    throw InputError(fmt::format("{}: {}", c.source(), e.what()));
  }
  return s;
}

int run_pbm_case(const Case& c, const RunOptions& opt, const compartments::Network* network) {
  // 1. the case
  const PbmSetup setup = pbm_setup_checked(c, network);
  const pbm::PbmSpec& s = setup.spec;
  // 2. the model
  auto model = pbm::make_model(s);
  if (opt.verbose)
    std::fprintf(stderr, "hsgsim: %d x %d sections, %d compartments, mechanisms: %s\nhsgsim: %s\n", model->grid().ns(),
                 model->grid().nl(), model->compartments(), fmt::format("{}", fmt::join(model->mechanism_names(), ", ")).c_str(),
                 setup.beta0_convention.c_str());
  // 3. integrate, with progress at every output time and between CVODE's internal steps
  //    (one output interval of a stiff run can take minutes), which also hear Ctrl-C and
  //    the wall-clock limit (run/stop.hpp)
  Progress progress("pbm", s.t_end, opt.quiet);
  long steps_done = 0, calls = 0;
  auto last_update = std::chrono::steady_clock::now();
  const pbm::PbmResult r = pbm::integrate(
      s, *model,
      [&](double t, const pbm::IntegratorStats& st) {
        steps_done = st.steps;
        calls = 0;
        progress.update(t, st.steps);
        return true;
      },
      [&](double t) {
        ++calls;  // one call before every internal step
        const auto now = std::chrono::steady_clock::now();
        if (now - last_update > std::chrono::milliseconds(500)) {
          last_update = now;
          progress.update(t, steps_done + calls - 1);
        }
        return stop_requested();
      });
  progress.finish(r.stats.steps, r.failed ? "failed" : r.stopped ? "stopped" : "done");
  // 4. outputs, each written under a temporary name and renamed when complete: the states
  //    at the output times reached, and after a failure or an interruption the last state
  std::filesystem::create_directories(opt.out_dir);
  const std::filesystem::path dir(opt.out_dir);
  PbmOutputInfo info{c.text(), c.source(), setup.beta0_convention, "complete", setup.exchange_convention, c.effective_text()};
  if (r.failed) {
    pbm::PbmResult partial = r;
    partial.time.push_back(r.failure_time);
    partial.state.push_back(r.last_good);
    info.status = "failed: " + r.failure;
    const auto sums = summarise_outputs(s, *model, partial);
    write_atomically((dir / "pbm.failed.h5").string(), [&](const std::string& f) { write_pbm_h5(f, s, *model, partial, sums, info); });
    std::fprintf(stderr, "hsgsim: numerical failure: %s\nhsgsim: the outputs up to t = %.6g s and the last good state are in %s\n",
                 r.failure.c_str(), r.failure_time, (dir / "pbm.failed.h5").c_str());
    return 3;
  }
  if (r.stopped) {
    pbm::PbmResult partial = r;
    if (partial.time.empty() || r.stop_time > partial.time.back()) {
      partial.time.push_back(r.stop_time);
      partial.state.push_back(r.last_good);
    }
    const std::string why = stop_text();
    info.status = fmt::format("interrupted: {} at t = {:.6g} s", why, r.stop_time);
    const auto sums = summarise_outputs(s, *model, partial);
    write_atomically((dir / "pbm.h5").string(), [&](const std::string& f) { write_pbm_h5(f, s, *model, partial, sums, info); });
    write_atomically((dir / "summary.csv").string(), [&](const std::string& f) { write_summary_csv(f, partial, sums); });
    std::fprintf(stderr, "hsgsim: %s at t = %.6g s of %.6g s; the outputs reached (%zu) and the last state are in %s and %s\n",
                 why.c_str(), r.stop_time, s.t_end, r.time.size(), (dir / "pbm.h5").c_str(), (dir / "summary.csv").c_str());
    return 130;
  }
  const auto sums = summarise_outputs(s, *model, r);
  write_atomically((dir / "pbm.h5").string(), [&](const std::string& f) { write_pbm_h5(f, s, *model, r, sums, info); });
  write_atomically((dir / "summary.csv").string(), [&](const std::string& f) { write_summary_csv(f, r, sums); });
  const auto& last = sums.back();
  const auto& first = sums.front();
  const double solid = last.solid_mass + last.outside_solid, liquid = last.liquid_mass + last.outside_liquid;
  if ((solid > 0 && last.outside_solid > 1e-6 * solid) || (liquid > 0 && last.outside_liquid > 1e-6 * liquid))
    std::fprintf(stderr, "hsgsim: warning: %.3g of the solid mass (%.3g kg) and %.3g of the liquid mass (%.3g kg) have left the grid "
                 "through its largest sections (solid or liquid axis); add sections to [pbm.grid] solid_mass or liquid_mass\n",
                 solid > 0 ? last.outside_solid / solid : 0.0, last.outside_solid, liquid > 0 ? last.outside_liquid / liquid : 0.0,
                 last.outside_liquid);
  // 5. plot (matplotlib); a missing Python is a warning, the data are written
  run_plot("plot_psd.py", {(dir / "pbm.h5").string()}, {(dir / "psd.png").string()}, opt.quiet);
  if (!opt.quiet) {
    std::printf("hsgsim: t = %g s: d50 %.4g -> %.4g mm, %zu outputs in %s (pbm.h5, summary.csv, psd.png)\n", s.t_end, first.d50 * 1e3,
                last.d50 * 1e3, r.time.size(), opt.out_dir.c_str());
    std::printf("hsgsim: %s\n", describe_positivity(s, r, positivity_report(*model, r)).c_str());
  }
  if (opt.verbose)
    std::fprintf(stderr, "hsgsim: CVODE: %ld steps, %ld rhs, %ld GMRES iterations, %ld preconditioner setups, %ld error-test failures\n",
                 r.stats.steps, r.stats.rhs_evals + r.stats.lin_rhs_evals, r.stats.lin_iters, r.stats.prec_setups, r.stats.err_test_fails);
  return 0;
}

}  // namespace hsgsim::pipeline
