#include "pipeline/report/plots.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#ifndef HSGSIM_SCRIPTS_DIR
#define HSGSIM_SCRIPTS_DIR "scripts"
#endif

extern char** environ;

namespace hsgsim::pipeline {

namespace fs = std::filesystem;

std::string find_script(const std::string& script) {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("HSGSIM_SCRIPTS_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "hsgsim" / "scripts");
  dirs.emplace_back(HSGSIM_SCRIPTS_DIR);
  for (const auto& d : dirs) {
    const fs::path p = d / script;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

int start_child(const std::vector<std::string>& argv, const std::string& log, std::string& error, const std::vector<std::string>& env) {
  if (argv.empty()) {
    error = "no program";
    return -1;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  posix_spawn_file_actions_init(&fa);
  posix_spawnattr_init(&at);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (log.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  // own process group (a terminal's Ctrl-C goes to hsgsim only); default signal dispositions
  // and an empty mask in the child, whatever hsgsim had installed
  sigset_t def, none;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  sigaddset(&def, SIGPIPE);
  sigemptyset(&none);
  posix_spawnattr_setpgroup(&at, 0);
  posix_spawnattr_setsigdefault(&at, &def);
  posix_spawnattr_setsigmask(&at, &none);
  posix_spawnattr_setflags(&at, static_cast<short>(POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK));
  pid_t pid = -1;
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e) {
    const std::string_view var(*e);
    const auto name = var.substr(0, var.find('=') + 1);
    // a child is a program of its own, not a rank of the job this one may belong to (hsgsim
    // sweep under mpirun): without the launcher's variables, a child that starts MPI (hypre's
    // multigrid) starts it as a singleton instead of joining the parent's job
    // (the job's identity only: a user's OMPI_MCA_ tuning, e.g. of the shared-memory transport, stays)
    if (name.starts_with("OMPI_COMM_WORLD_") || name.starts_with("OMPI_UNIVERSE_SIZE") || name.starts_with("OMPI_MCA_orte_") ||
        name.starts_with("OMPI_MCA_ess") || name.starts_with("OMPI_MCA_pmix") || name.starts_with("OMPI_FIRST_RANKS") || name.starts_with("OMPI_FILE_LOCATION") ||
        name.starts_with("OMPI_APP_CTX") || name.starts_with("OMPI_NUM_APP_CTX") || name.starts_with("OMPI_ARGV") || name.starts_with("OMPI_COMMAND") ||
        name.starts_with("PMIX_") || name.starts_with("PMI_"))
      continue;
    if (std::none_of(env.begin(), env.end(), [&](const std::string& x) { return x.rfind(name, 0) == 0; })) envp.push_back(*e);
  }
  for (const auto& x : env) envp.push_back(const_cast<char*>(x.c_str()));
  envp.push_back(nullptr);
  const int rc = posix_spawn(&pid, args[0], &fa, &at, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  if (rc != 0) {
    error = std::strerror(rc);
    return -1;
  }
  return static_cast<int>(pid);
}

ChildResult run_child(const std::vector<std::string>& argv, double timeout_s) {
  ChildResult r;
  const pid_t pid = start_child(argv, "", r.error);
  if (pid < 0) return r;
  r.started = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                 std::chrono::duration<double>(timeout_s));
  int st = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &st, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      r.error = std::strerror(errno);
      return r;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      kill(-pid, SIGKILL);
      while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
      }
      r.timed_out = true;
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(st)) {
    r.exited = true;
    r.status = WEXITSTATUS(st);
  }
  return r;
}

bool run_plot(const std::string& script, const std::vector<std::string>& inputs, const std::vector<std::string>& outputs, bool quiet) {
  constexpr const char* python = "/usr/bin/python3";
  constexpr double limit_s = 300.0;  // a first matplotlib run builds its font cache
  if (const char* env = std::getenv("HSGSIM_PLOTS"); env && std::string(env) == "off") return false;  // asked for no plots: silent
  const std::string path = find_script(script);
  std::string why;
  bool ok = false;
  if (path.empty()) {
    why = fmt::format("{} not found (set HSGSIM_SCRIPTS_DIR to the folder of hsgsim's scripts)", script);
  } else {
    // -I: isolated (no PYTHON* variables, no user site): Debian's own modules only
    std::vector<std::string> argv = {python, "-I", path};
    for (const auto& i : inputs) argv.push_back(i);
    for (const auto& o : outputs) argv.push_back(o + ".tmp.png");
    const ChildResult c = run_child(argv, limit_s);
    ok = c.exited && c.status == 0;
    if (!c.started) why = fmt::format("cannot start {}: {}", python, c.error);
    else if (c.timed_out) why = fmt::format("{} took longer than {:g} s and was stopped", script, limit_s);
    else if (!ok) why = fmt::format("{} failed", script);
  }
  for (const auto& o : outputs) {
    std::error_code ec;
    if (ok) fs::rename(o + ".tmp.png", o, ec);
    else fs::remove(o + ".tmp.png", ec);
    if (ok && ec) {
      ok = false;
      why = fmt::format("cannot write {}: {}", o, ec.message());
    }
  }
  if (!ok && !quiet)
    std::fprintf(stderr, "hsgsim: warning: no plot: %s (plots need /usr/bin/python3 with matplotlib and h5py); the data files are written\n",
                 why.c_str());
  return ok;
}

}  // namespace hsgsim::pipeline
