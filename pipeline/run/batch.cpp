#include "pipeline/run/batch.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <sys/resource.h>
#include <sys/wait.h>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "pipeline/case/case.hpp"
#include "pipeline/io/atomic.hpp"
#include "pipeline/io/flow_output.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/run/stop.hpp"

namespace hsgsim::pipeline {

namespace fs = std::filesystem;

std::string self_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError(fmt::format("cannot find hsgsim's own executable (/proc/self/exe: {})", ec.message()));
  return exe.string();
}

std::vector<BatchResult> run_batch(const std::vector<BatchCase>& cases, int jobs, const std::function<void(std::size_t, const BatchResult&)>& done) {
  std::vector<BatchResult> out(cases.size());
  const std::string exe = self_executable();
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int child_threads = std::max(1, cores / std::max(1, std::min(jobs, static_cast<int>(cases.size()))));
  struct Running {
    std::size_t i;
    std::chrono::steady_clock::time_point t0;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  bool forwarded = false;
  while (next < cases.size() || !running.empty()) {
    if (stop_requested() && !forwarded) {
      for (const auto& [pid, r] : running) kill(-pid, SIGTERM);
      forwarded = true;
    }
    if (!stop_requested() && next < cases.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = next++;
      const fs::path d(cases[i].dir);
      fs::create_directories(d);
      std::vector<std::string> argv = {exe};
      argv.insert(argv.end(), cases[i].args.begin(), cases[i].args.end());
      std::string err;
      // the children share the cores: each gets its part as its threads (a two-fluid step uses
      // two, cfd::TwoFluidSpec::threads) unless the user or the case set OMP_NUM_THREADS
      std::vector<std::string> env = cases[i].env;
      const bool given = std::getenv("OMP_NUM_THREADS") != nullptr ||
                         std::any_of(env.begin(), env.end(), [](const std::string& e) { return e.rfind("OMP_NUM_THREADS=", 0) == 0; });
      if (!given) env.push_back(fmt::format("OMP_NUM_THREADS={}", child_threads));
      const int pid = start_child(argv, (d / "log.txt").string(), err, env);
      if (pid < 0) {
        write_text_atomically(d / "status.toml", fmt::format("status = \"failed\"\nexit_code = 1\nmessage = \"cannot start {}: {}\"\n", exe, err));
        continue;
      }
      running[pid] = {i, std::chrono::steady_clock::now()};
      continue;
    }
    int st = 0;
    rusage ru{};
    const pid_t w = wait4(-1, &st, WNOHANG, &ru);
    if (w > 0 && running.count(w)) {
      const Running r = running[w];
      running.erase(w);
      BatchResult& b = out[r.i];
      b.ran = true;
      b.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.t0).count();
      b.peak_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // kB on Linux
      if (done) done(r.i, b);
      continue;
    }
    if (w < 0 && errno != EINTR && errno != ECHILD) throw std::runtime_error(fmt::format("wait4: {}", std::strerror(errno)));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return out;
}

namespace {
// The last row of a CSV as column -> text ({} when the file is missing or empty).
std::map<std::string, std::string> last_row(const fs::path& p) {
  std::ifstream in(p);
  std::string header, line, last;
  if (!std::getline(in, header)) return {};
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::map<std::string, std::string> r;
  std::stringstream hs(header), ls(last);
  std::string h, v;
  while (std::getline(hs, h, ',')) {
    if (!std::getline(ls, v, ',')) v.clear();
    r[h] = v;
  }
  return r;
}
std::string get(const std::map<std::string, std::string>& m, const char* k) {
  const auto it = m.find(k);
  return it == m.end() ? std::string() : it->second;
}
}  // namespace

CaseOutputs read_case_status(const std::string& dir_text) {
  const fs::path dir(dir_text);
  CaseOutputs r;
  try {
    const toml::table st = toml::parse_file((dir / "status.toml").string());
    r.status = st["status"].value_or(std::string("failed"));
    const auto code = st["exit_code"].value<int64_t>();
    r.message = st["message"].value_or(std::string());
    if (code && *code != 0 && r.status != "interrupted") r.status = fmt::format("failed (exit {})", *code);
  } catch (const std::exception&) {
    r.message = "no status.toml: the case did not start (see log.txt)";
  }
  return r;
}

CaseOutputs read_case_outputs(const std::string& dir_text) {
  const fs::path dir(dir_text);
  CaseOutputs r = read_case_status(dir_text);
  if (const auto h = last_row(dir / "history.csv"); !h.empty()) {
    r.torque = get(h, "torque_N_m");
    r.mean_alpha = get(h, "mean_alpha_s");
    r.mean_theta = h.count("mean_theta_m2_s2") ? get(h, "mean_theta_m2_s2") : get(h, "theta_m2_s2");
    r.surface_velocity = get(h, "surface_velocity_m_s");
    r.bagnold_surface_velocity = get(h, "bagnold_surface_velocity_m_s");
  }
  if (fs::exists(dir / "flow.h5")) {
    try {
      const cfd::FlowField f = read_flow_h5((dir / "flow.h5").string());
      const auto a = f.scalars.find("alpha_s"), b = f.scalars.find("beta0");
      if (a != f.scalars.end() && b != f.scalars.end()) {
        double s = 0.0, w = 0.0;
        for (std::size_t i = 0; i < f.cells(); ++i) {
          s += a->second[i] * f.cell_volume[i] * b->second[i];
          w += a->second[i] * f.cell_volume[i];
        }
        if (w > 0.0) r.mean_beta0 = fmt::format("{:.9g}", s / w);
      }
    } catch (const std::exception&) {
      // a flow.h5 that cannot be read leaves the column empty; the status says what happened
    }
  }
  r.d50_end = get(last_row(dir / "summary.csv"), "d50_m");
  if (const auto t = last_row(dir / "timeline.csv"); !t.empty()) {  // a process: the last flow's torque, beta0 and Theta
    r.torque = get(t, "torque_N_m");
    r.mean_beta0 = get(t, "mean_beta0_m2_5_s");
    r.mean_theta = get(last_row(dir / "beta0_by_flow.csv"), "mean_theta_m2_s2");
  }
  return r;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' || c == '\r' ? ' ' : c);
  return q + "\"";
}

}  // namespace hsgsim::pipeline
