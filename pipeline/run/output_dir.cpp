#include "pipeline/run/output_dir.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "pipeline/case/case.hpp"
#include "pipeline/io/atomic.hpp"

namespace hsgsim::pipeline {

namespace fs = std::filesystem;

namespace {
std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"') o += "\\\"";
    else if (c == '\\') o += "\\\\";
    else if (c == '\n') o += "\\n";
    else if (c == '\t') o += "\\t";
    else if (c < 0x20 || c == 0x7f) o += fmt::format("\\u{:04x}", c);
    else o += ch;
  }
  return o + "\"";
}
}  // namespace

OutputDir::OutputDir(std::string path, std::vector<std::string> command_line) : path_(std::move(path)), command_(std::move(command_line)) {
  if (path_.empty()) throw InputError("--out \"\": empty path; give the output directory");
  const fs::path p(path_);
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(fmt::format("--out {}: exists and is not a directory; give a directory (it is created if absent)", path_));
  if (!fs::exists(st)) {
    fs::create_directories(p, ec);
    if (ec) throw InputError(fmt::format("--out {}: cannot create the directory: {}", path_, ec.message()));
    created_ = true;
  }
  // a probe: can a file be created, written and removed here?
  const std::string probe = (p / fmt::format(".hsgsim-probe-{}", static_cast<long>(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int e = errno;
    if (created_) fs::remove(p, ec);
    throw InputError(fmt::format("--out {}: cannot write in the directory: {}", path_, std::strerror(e)));
  }
  const bool wrote = ::write(fd, "hsgsim\n", 7) == 7 && ::fsync(fd) == 0;
  const int e = errno;
  ::close(fd);
  ::unlink(probe.c_str());
  if (!wrote) {
    if (created_) fs::remove(p, ec);
    throw InputError(fmt::format("--out {}: cannot write in the directory: {}", path_, std::strerror(e)));
  }
}

void OutputDir::write_status(const std::string& status, int exit_code, const std::string& message) const {
  std::string t = fmt::format("# hsgsim: the state of this output set (docs/outputs.md)\nstatus = {}\n", toml_string(status));
  if (exit_code >= 0) t += fmt::format("exit_code = {}\n", exit_code);
  if (!message.empty()) t += fmt::format("message = {}\n", toml_string(message.substr(0, 2000)));
  std::string cmd;
  for (const auto& a : command_) {
    if (!cmd.empty()) cmd += ", ";
    cmd += toml_string(a.substr(0, 1000));
  }
  t += fmt::format("command = [{}]\nstarted = {}\n", cmd, toml_string(started_));
  if (exit_code >= 0) t += fmt::format("finished = {}\n", toml_string(now_utc()));
  write_text_atomically(fs::path(path_) / "status.toml", t);
}

void OutputDir::mark_running() {
  started_ = now_utc();
  write_status("incomplete", -1, fmt::format("running (pid {}); a run that ended without rewriting this file did not finish",
                                             static_cast<long>(::getpid())));
  marked_ = true;
}

void OutputDir::finish(int exit_code, const std::string& message) {
  std::error_code ec;
  if (exit_code != 0 && exit_code != 130 && created_) {
    // nothing but the marker (and stray temporaries) in a directory this run created: remove it
    bool only_marker = true;
    for (const auto& e : fs::directory_iterator(path_, ec)) {
      const std::string n = e.path().filename().string();
      if (n != "status.toml" && n.rfind(".hsgsim-probe-", 0) != 0) only_marker = false;
    }
    if (!ec && only_marker) {
      fs::remove_all(path_, ec);
      if (!ec) return;
    }
  }
  if (!marked_) return;  // the run never started its work: an existing DIR is left as it was
  const std::string status = exit_code == 0 ? "complete" : exit_code == 130 ? "interrupted" : "failed";
  try {
    write_status(status, exit_code, message);
  } catch (const std::exception&) {
    // the directory became unwritable during the run: the exit code and stderr say what happened
  }
}

}  // namespace hsgsim::pipeline
