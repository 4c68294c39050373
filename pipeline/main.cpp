//! hsgsim: the command line. Exit codes: 0 ok, 1 internal error (a bug), 2 bad input or an
//! unusable output location, 3 a numerical failure (the last good state is written), 130
//! interrupted (SIGINT/SIGTERM or the --max-wall limit; the last good state is written).
//!
//! Every command first checks everything it can before any work (the case, the chain, the
//! output directory), then marks DIR/status.toml "incomplete", runs, and marks the result.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <H5Cpp.h>
#include <fmt/format.h>

#include "pbm/integrator.hpp"
#include "pipeline/case/case.hpp"
#include "pipeline/case/schema.hpp"
#include "pipeline/case/units.hpp"
#include "pipeline/run/cfd_case.hpp"
#include "pipeline/run/check.hpp"
#include "pipeline/run/output_dir.hpp"
#include "pipeline/run/process.hpp"
#include "pipeline/run/run_cfd.hpp"
#include "pipeline/run/run_compartments.hpp"
#include "pipeline/run/run_pbm.hpp"
#include "pipeline/run/stop.hpp"
#include "pipeline/run/study.hpp"
#include "pipeline/run/sweep.hpp"

#ifdef HSGSIM_HAVE_MPI
#include <mpi.h>
#endif

#ifndef HSGSIM_VERSION
#define HSGSIM_VERSION "0.0.0"
#endif

using namespace hsgsim::pipeline;

namespace {

// --max-wall: seconds, or a time with a unit ("90 min").
double parse_max_wall(const std::string& text) {
  if (text.empty()) return 0.0;
  Quantity q;
  try {
    q = parse_quantity(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("--max-wall {}: {}; allowed: a time > 0, e.g. 3600 or \"90 min\"", text.substr(0, 80), e.what()));
  }
  if (!(q.dim == Dimension{{0, 0, 1}}) && !(q.dim == Dimension{}))
    throw InputError(fmt::format("--max-wall {}: not a time; allowed: a time > 0, e.g. 3600 or \"90 min\"", text.substr(0, 80)));
  if (!(q.value > 0.0)) throw InputError(fmt::format("--max-wall {}: must be > 0 s", text.substr(0, 80)));
  return q.value;
}

const char* exit_message(int rc) {
  switch (rc) {
    case 0: return "";
    case 3: return "numerical failure; the last good state is in the *.failed.* files (see stderr)";
    case 130: return "interrupted";
    default: return "failed";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hsgsim: granule growth in high-shear granulators (CFD -> compartments -> population balance)"};
  app.set_version_flag("--version", std::string("hsgsim ") + HSGSIM_VERSION);
  app.require_subcommand(1);
  RunOptions opt;
  std::vector<std::string> sets;
  std::string max_wall;
  app.add_option("--set", sets, "Override a case key: --set pbm.time.end=\"2 min\" (repeatable)")->type_name("KEY=VALUE");
  app.add_flag("-q,--quiet", opt.quiet, "No progress or messages, errors only");
  app.add_flag("-v,--verbose", opt.verbose, "Log the models, coefficients and solver statistics");

  std::string case_file, out_dir;
  auto* pbm = app.add_subcommand("pbm", "Run the population balance of a case");
  pbm->add_option("CASE", case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  pbm->add_option("--out", out_dir, "Output directory")->required();
  auto* cfd = app.add_subcommand("cfd", "Run the granular-flow scene of a case ([cfd])");
  cfd->add_option("CASE", case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  cfd->add_option("--out", out_dir, "Output directory")->required();
  cfd->add_option("--restart", opt.restart_dir, "Transient scenes: continue from DIR/checkpoint.h5")->check(CLI::ExistingDirectory);
  CompartmentsCommand comp_cmd;
  std::string comp_case, comp_method;
  std::vector<std::string> field_maps;
  auto* comp = app.add_subcommand("compartments", "Build compartments and exchange flows from flow snapshots (flow.h5 or VTK)");
  comp->add_option("SNAPSHOT", comp_cmd.snapshots, "Snapshots on one mesh (a time series is averaged)")->required()->check(CLI::ExistingFile);
  comp->add_option("--out", out_dir, "Output directory")->required();
  comp->add_option("--method", comp_method, "threshold | metis | auto (overrides compartments.method)")
      ->check(CLI::IsMember({"threshold", "metis", "auto"}));
  comp->add_option("--case", comp_case, "Case file with [material] and [compartments]")->check(CLI::ExistingFile);
  comp->add_option("--field", field_maps, "Map a field: --field alpha_s=alpha.particles (targets alpha_s, U_s, Theta, beta0)")
      ->type_name("TARGET=NAME");
  auto* run = app.add_subcommand("run", "Run the whole chain on a case (no CASE: the built-in default case)");
  run->add_option("CASE", case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output directory")->required();
  run->add_option("--restart", opt.restart_dir, "Continue a process from DIR/process_checkpoint.h5, or the flow of a transient scene from DIR/checkpoint.h5")->check(CLI::ExistingDirectory);
  auto* check = app.add_subcommand("check", "Validate a case file and exit");
  check->add_option("CASE", case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  auto* schema_cmd = app.add_subcommand("schema", "Print every case key (type, unit, default, range, doc) as markdown");
  SweepOptions sweep_opt;
  std::string only;
  auto* sweep = app.add_subcommand("sweep", "A parameter study: run a case for the product (or --zip) of varied values; DIR/sweep.csv");
  sweep->add_option("CASE", sweep_opt.case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--out", out_dir, "Output directory")->required();
  sweep->add_option("--vary", sweep_opt.vary, "KEY=v1,v2,... (repeatable; values as --set takes them, e.g. cfd.disc_impeller.speed='\"800 rpm\"','\"1500 rpm\"')")
      ->type_name("KEY=VALUES")
      ->required();
  sweep->add_flag("--zip", sweep_opt.zip, "Pair the lists element by element instead of their product");
  sweep->add_option("--only", only, "cfd: run just the flow of each case (hsgsim cfd)")->check(CLI::IsMember({"cfd"}));
  sweep->add_option("-j,--jobs", sweep_opt.jobs, "Cases run at a time (processes; under mpirun: per rank)")->check(CLI::Range(1, 256));
  StudyOptions study_opt;
  auto* study = app.add_subcommand("study", "Speed against accuracy: a case at a ladder of one setting; DIR/study.csv, DIR/study_pareto.png");
  study->add_option("CASE", study_opt.case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  study->add_option("--out", out_dir, "Output directory")->required();
  study->add_option("--ladder", study_opt.ladders, "KEY=v1,v2,... (e.g. cfd.mesh.cells=25,50,100,200; repeatable: zipped, e.g. a 2D mesh's cells_r and cells_z)")
      ->type_name("KEY=VALUES")
      ->required();
  std::string study_only;
  study->add_option("--only", study_only, "cfd: run just the flow of each setting (hsgsim cfd)")->check(CLI::IsMember({"cfd"}));
  study->add_option("--target", study_opt.target, "Relative error for the cheapest-setting line (default 0.01)");
  study->add_option("-j,--jobs", study_opt.jobs, "Runs at a time (processes)")->check(CLI::Range(1, 256));
  for (auto* sc : {pbm, cfd, comp, run, check, schema_cmd, sweep, study}) {
    sc->add_option("--set", sets, "Override a case key (repeatable)")->type_name("KEY=VALUE");
    sc->add_flag("-q,--quiet", opt.quiet, "No progress or messages");
    sc->add_flag("-v,--verbose", opt.verbose, "Log models, coefficients and solver statistics");
  }
  for (auto* sc : {pbm, cfd, comp, run, sweep, study})
    sc->add_option("--max-wall", max_wall,
                   "Wall-clock limit: the run stops when it is reached, writes its last good state and exits 130 (seconds, or \"90 min\")")
        ->type_name("TIME");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::unique_ptr<OutputDir> out;
  std::string message;
  int rc = 1;
  try {
    if (schema_cmd->parsed()) {
      std::fputs(schema_markdown().c_str(), stdout);
      return 0;
    }
    opt.max_wall_s = parse_max_wall(max_wall);
    const std::vector<std::string> command_line(argv, argv + argc);
    if (study->parsed()) {
      opt.command = "study";
      study_opt.sets = sets;
      study_opt.only_cfd = study_only == "cfd";
      opt.out_dir = out_dir;
      out = std::make_unique<OutputDir>(out_dir, command_line);
      const StopGuard guard(opt.max_wall_s);
      out->mark_running();
      rc = run_study(study_opt, opt);
    } else if (sweep->parsed()) {
      opt.command = "sweep";
      sweep_opt.sets = sets;
      sweep_opt.only_cfd = only == "cfd";
#ifdef HSGSIM_HAVE_MPI
      // under mpirun (Open MPI or a PMI launcher): one rank per process, rank 0 writes the table
      if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
        MPI_Init(&argc, &argv);
        MPI_Comm_rank(MPI_COMM_WORLD, &sweep_opt.rank);
        MPI_Comm_size(MPI_COMM_WORLD, &sweep_opt.ranks);
        std::atexit([] { MPI_Finalize(); });
      }
#endif
      opt.out_dir = out_dir;
      if (sweep_opt.rank == 0) {
        out = std::make_unique<OutputDir>(out_dir, command_line);
      }
#ifdef HSGSIM_HAVE_MPI
      if (sweep_opt.ranks > 1) MPI_Barrier(MPI_COMM_WORLD);  // DIR exists before the other ranks write into it
#endif
      const StopGuard guard(opt.max_wall_s);
      if (out) out->mark_running();
      rc = run_sweep(sweep_opt, opt);
    } else if (comp->parsed()) {
      opt.command = "compartments";
      const Case cc = comp_case.empty() ? Case::from_string("", "<no case>", sets) : Case::from_file(comp_case, sets);
      if (!comp_method.empty()) comp_cmd.method = comp_method;
      for (const auto& m : field_maps) {
        const auto eq = m.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == m.size())
          throw InputError(fmt::format("--field {}: expected TARGET=NAME, e.g. alpha_s=alpha.particles", m.substr(0, 80)));
        const std::string target = m.substr(0, eq);
        if (target != "alpha_s" && target != "U_s" && target != "Theta" && target != "beta0")
          throw InputError(fmt::format("--field {}: unknown target '{}'; allowed: alpha_s, U_s, Theta, beta0", m.substr(0, 80), target.substr(0, 80)));
        comp_cmd.rename[target] = m.substr(eq + 1);
      }
      opt.out_dir = out_dir;
      out = std::make_unique<OutputDir>(out_dir, command_line);
      const StopGuard guard(opt.max_wall_s);
      out->mark_running();
      rc = run_compartments(cc, comp_cmd, opt);
    } else {
      const Case c = case_file.empty() ? Case::from_string(default_process_text(), "<built-in default case>", sets)
                                       : Case::from_file(case_file, sets);
      const bool has_cfd = c.has("cfd"), has_pbm = c.has("pbm");
      if (check->parsed()) {
        if (!has_cfd && !has_pbm && !c.has("compartments"))
          throw InputError(fmt::format("{}: the case has none of [cfd], [compartments], [pbm]; nothing to check", c.source()));
        check_case(c, true, true);
        if (!opt.quiet) std::printf("%s: ok\n", c.source().c_str());
        return 0;
      }
      // 1. everything that can be checked before any work
      if (cfd->parsed()) {
        opt.command = "cfd";
        if (!has_cfd) throw InputError(fmt::format("{}: hsgsim cfd needs a [cfd] table (cfd.scene = ...)", c.source()));
        check_case(c, true, false);
      } else if (pbm->parsed()) {
        opt.command = "pbm";
        if (!has_pbm) throw InputError(fmt::format("{}: hsgsim pbm needs a [pbm] table", c.source()));
        check_case(c, false, true);
      } else {
        opt.command = "run";
        if (!has_cfd && !has_pbm) throw InputError(fmt::format("{}: the case has neither [cfd] nor [pbm]; nothing to run", c.source()));
        if (!opt.restart_dir.empty() && !has_cfd)
          throw InputError(fmt::format("--restart {}: the case {} has no [cfd] flow to continue", opt.restart_dir, c.source()));
        check_case(c, true, true);
      }
      // 2. the output directory, then the work
      opt.out_dir = out_dir;
      out = std::make_unique<OutputDir>(out_dir, command_line);
      const StopGuard guard(opt.max_wall_s);
      out->mark_running();
      if (cfd->parsed()) {
        rc = run_cfd_case(c, opt);
      } else if (pbm->parsed()) {
        rc = run_pbm_case(c, opt);
      } else if (c.has("process")) {
        rc = run_process(c, opt);  // a granulation over its stages (run/process.hpp)
      } else if (!has_cfd) {
        rc = run_pbm_case(c, opt);
      } else {
        // run: the flow, then (a chain) its compartments and the PBM on them, in memory (the
        // files are outputs: flow.h5, network.h5, pbm.h5)
        FlowOutcome flow;
        RunOptions fo = opt;
        fo.flow_out = &flow;
        rc = run_cfd_case(c, fo);
        if (rc == 0 && has_pbm) {
          if (c.has("compartments")) {
            CompartmentsCommand chain;
            chain.flow = &flow.field;
            chain.flow_label = fmt::format("the flow of {}", c.source());
            hsgsim::compartments::Network net;
            chain.network_out = &net;
            rc = run_compartments(c, chain, opt);
            if (rc == 0) rc = run_pbm_case(c, opt, &net);
          } else {
            rc = run_pbm_case(c, opt);
          }
        }
      }
      if (rc == 130) message = stop_text();
    }
    if (message.empty()) message = exit_message(rc);
  } catch (const InputError& e) {
    std::fprintf(stderr, "hsgsim: error: %s\n", e.what());
    rc = 2;
    message = e.what();
  } catch (const hsgsim::pbm::SolverError& e) {
    std::fprintf(stderr, "hsgsim: numerical failure: %s\n", e.what());
    rc = 3;
    message = e.what();
  } catch (const std::filesystem::filesystem_error& e) {
    // a file the user named cannot be read, or an output cannot be written
    message = fmt::format("cannot {} {}: {}", std::string(e.what()).find("write") != std::string::npos ? "write" : "access", e.path1().string(),
                          e.code().message());
    std::fprintf(stderr, "hsgsim: error: %s (%s)\n", message.c_str(), e.what());
    rc = 2;
  } catch (const H5::Exception& e) {
    message = fmt::format("HDF5: {} ({})", e.getDetailMsg(), e.getFuncName());
    std::fprintf(stderr, "hsgsim: internal error: %s\n", message.c_str());
    rc = 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hsgsim: internal error: %s\n", e.what());
    rc = 1;
    message = std::string("internal error: ") + e.what();
  } catch (...) {
    std::fprintf(stderr, "hsgsim: internal error: an unknown exception\n");
    rc = 1;
    message = "internal error: an unknown exception";
  }
  if (out) out->finish(rc, message);
  return rc;
}
