#include "pipeline/run/sweep.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#ifdef HSGSIM_HAVE_MPI
#include <mpi.h>
#endif

#include "pipeline/case/schema.hpp"
#include "pipeline/io/atomic.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/run/batch.hpp"
#include "pipeline/run/check.hpp"
#include "pipeline/run/stop.hpp"

namespace hsgsim::pipeline {

namespace fs = std::filesystem;

namespace {
std::string cut(const std::string& s, std::size_t n = 80) { return s.size() > n ? s.substr(0, n) + "..." : s; }
}  // namespace

Varied parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--vary {}: expected KEY=v1,v2,... (e.g. --vary material.restitution=0.8,0.9)", cut(text)));
  Varied v;
  v.key = text.substr(0, eq);
  if (!find_key(v.key) || find_key(v.key)->type == KeyType::table || find_key(v.key)->type == KeyType::table_array)
    throw InputError(fmt::format("--vary {}: unknown key '{}'{}", cut(text), cut(v.key),
                                 find_key(v.key)                   ? "; it is a table, not a value"
                                 : !renamed_key(v.key).empty()     ? fmt::format("; it has moved to its model's table; allowed: {}", renamed_key(v.key))
                                                                   : fmt::format("; did you mean {}?", nearest_key(v.key))));
  // split at commas outside quotes and brackets
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (std::size_t i = eq + 1; i < text.size(); ++i) {
    const char ch = text[i];
    if (quote) {
      if (ch == quote) quote = 0;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '[' || ch == '{') {
      ++depth;
    } else if (ch == ']' || ch == '}') {
      --depth;
    } else if (ch == ',' && depth == 0) {
      v.values.push_back(cur);
      cur.clear();
      continue;
    }
    cur += ch;
  }
  v.values.push_back(cur);
  for (const auto& x : v.values)
    if (x.find_first_not_of(" \t") == std::string::npos) throw InputError(fmt::format("--vary {}: an empty value", cut(text)));
  if (v.values.size() > 10000) throw InputError(fmt::format("--vary {}: {} values; allowed: at most 10000", cut(text), v.values.size()));
  return v;
}

std::vector<std::vector<std::size_t>> sweep_cases(const std::vector<Varied>& v, bool zip) {
  std::vector<std::vector<std::size_t>> out;
  if (v.empty()) return out;
  if (zip) {
    for (const auto& x : v)
      if (x.values.size() != v.front().values.size())
        throw InputError(fmt::format("--zip: --vary {} has {} values, --vary {} has {}; allowed: lists of one length", v.front().key,
                                     v.front().values.size(), x.key, x.values.size()));
    for (std::size_t i = 0; i < v.front().values.size(); ++i) out.emplace_back(v.size(), i);
    return out;
  }
  double n = 1.0;
  for (const auto& x : v) n *= static_cast<double>(x.values.size());
  if (n > 10000) throw InputError(fmt::format("--vary: the product is {:g} cases; allowed: at most 10000 (--zip pairs the lists instead)", n));
  std::vector<std::size_t> idx(v.size(), 0);
  for (;;) {
    out.push_back(idx);
    std::size_t k = v.size();
    while (k > 0) {
      --k;
      if (++idx[k] < v[k].values.size()) break;
      idx[k] = 0;
      if (k == 0) return out;
    }
  }
}

int run_sweep(const SweepOptions& s, const RunOptions& opt) {
  // 1. every case checked before any runs
  std::vector<Varied> vary;
  for (const auto& t : s.vary) vary.push_back(parse_vary(t));
  if (vary.empty()) throw InputError("hsgsim sweep needs at least one --vary KEY=v1,v2,...");
  for (std::size_t i = 0; i < vary.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (vary[i].key == vary[j].key) throw InputError(fmt::format("--vary {}: the key is varied twice", vary[i].key));
  const auto cases = sweep_cases(vary, s.zip);
  struct Case1 {
    std::vector<std::string> sets;
    std::vector<std::string> si;  // the varied values in SI (numbers) or as given
  };
  const Case base = Case::from_file(s.case_file);  // read once; each case is it with its overrides
  std::vector<Case1> all;
  for (const auto& idx : cases) {
    Case1 k;
    k.sets = s.sets;
    for (std::size_t v = 0; v < vary.size(); ++v) k.sets.push_back(vary[v].key + "=" + vary[v].values[idx[v]]);
    const Case c = Case::from_string(base.text(), base.source(), k.sets);
    if (s.only_cfd && !c.has("cfd")) throw InputError(fmt::format("{}: --only cfd needs a [cfd] table", c.source()));
    check_case(c, true, !s.only_cfd);
    for (std::size_t v = 0; v < vary.size(); ++v) {
      const std::string& key = vary[v].key;
      switch (find_key(key)->type) {
        case KeyType::quantity: k.si.push_back(fmt::format("{:.9g}", c.quantity(key))); break;
        case KeyType::real: k.si.push_back(fmt::format("{:.9g}", c.real(key))); break;
        case KeyType::integer: k.si.push_back(fmt::format("{}", c.integer(key))); break;
        case KeyType::string: k.si.push_back(c.string(key)); break;
        default: k.si.push_back(vary[v].values[idx[v]]);
      }
    }
    all.push_back(std::move(k));
  }
  const fs::path dir(opt.out_dir);
  const std::string case_abs = fs::absolute(s.case_file).string();
  if (!opt.quiet && s.rank == 0)
    std::printf("hsgsim: sweep of %zu cases (%s) over %s, %d at a time%s; outputs in %s\n", all.size(), s.zip ? "zip" : "product", case_abs.c_str(),
                s.jobs, s.ranks > 1 ? fmt::format(" on each of {} MPI ranks", s.ranks).c_str() : "", opt.out_dir.c_str());

  // 2. this rank's cases, s.jobs at a time
  auto case_dir = [&](std::size_t n) { return dir / "cases" / fmt::format("{}", n + 1); };
  std::vector<std::size_t> mine;
  std::vector<BatchCase> batch;
  for (std::size_t n = 0; n < all.size(); ++n)
    if (static_cast<int>(n % static_cast<std::size_t>(s.ranks)) == s.rank) {
      mine.push_back(n);
      BatchCase b{{s.only_cfd ? "cfd" : "run", case_abs, "--out", case_dir(n).string(), "-q"}, case_dir(n).string(), {}};
      for (const auto& x : all[n].sets) {
        b.args.emplace_back("--set");
        b.args.push_back(x);
      }
      batch.push_back(std::move(b));
    }
  (void)run_batch(batch, s.jobs, [&](std::size_t i, const BatchResult& r) {
    const std::size_t n = mine[i];
    write_text_atomically(case_dir(n) / "sweep_wall_s.txt", fmt::format("{:.3f}\n", r.wall_s));
    if (!opt.quiet) {
      std::printf("hsgsim: case %zu of %zu: %s (%.1f s)\n", n + 1, all.size(), read_case_status(case_dir(n).string()).status.c_str(), r.wall_s);
      std::fflush(stdout);
    }
  });
#ifdef HSGSIM_HAVE_MPI
  if (s.ranks > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
  const bool stopped = stop_requested();
  if (s.rank != 0) return stopped ? 130 : 0;

  // 3. the table (rank 0)
  std::string t = "case";
  for (const auto& v : vary) t += "," + csv_field(v.key);
  t += ",status,torque_N_m,mean_alpha_s,mean_theta_m2_s2,mean_beta0_m2_5_s,d50_end_m,wall_s,message\n";
  int failed = 0;
  for (std::size_t n = 0; n < all.size(); ++n) {
    CaseOutputs r;
    std::string wall;
    if (fs::exists(case_dir(n) / "status.toml")) {
      r = read_case_outputs(case_dir(n).string());
      std::ifstream wf(case_dir(n) / "sweep_wall_s.txt");
      std::getline(wf, wall);
    } else {
      r.status = "not run";
      r.message = stopped ? "the sweep was interrupted first" : "";
    }
    if (r.status != "complete") ++failed;
    t += fmt::format("{}", n + 1);
    for (const auto& x : all[n].si) t += "," + csv_field(x);
    t += fmt::format(",{},{},{},{},{},{},{},{}\n", csv_field(r.status), r.torque, r.mean_alpha, r.mean_theta, r.mean_beta0, r.d50_end, wall,
                     csv_field(r.message));
  }
  write_text_atomically(dir / "sweep.csv", t);
  std::vector<std::string> pngs;
  for (const auto& v : vary) {
    const KeySpec* spec = find_key(v.key);
    if (spec->type == KeyType::quantity || spec->type == KeyType::real || spec->type == KeyType::integer)
      pngs.push_back((dir / fmt::format("sweep_{}.png", v.key)).string());
  }
  if (!pngs.empty()) (void)run_plot("plot_sweep.py", {(dir / "sweep.csv").string()}, pngs, opt.quiet);
  if (!opt.quiet)
    std::printf("hsgsim: sweep %s: %zu cases, %d not complete; %s\n", stopped ? "interrupted" : "done", all.size(), failed,
                (dir / "sweep.csv").c_str());
  return stopped ? 130 : 0;
}

}  // namespace hsgsim::pipeline
