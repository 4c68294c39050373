#pragma once
//! \file pipeline/run/output_dir.hpp
//! The output directory of a run (`--out DIR`), checked before any work and marked while
//! the run goes on. Before work: the path must name a directory that exists or can be
//! created, and a file can be written in it (a probe file is created and removed), so an
//! unwritable DIR (no permission, a regular file, "", /dev/full) is an InputError at once,
//! not after a solve. While the run goes on, DIR/status.toml says `status = "incomplete"`;
//! it is replaced (atomically) when the run ends by "complete", "failed" (exit 2 or 3, with
//! the message), or "interrupted" (exit 130). A run killed outright leaves "incomplete", so
//! an output set is always either complete or marked as not. A directory the run created
//! that holds nothing but the marker when the run fails is removed again: a failed run
//! leaves no empty output directory.
#include <string>
#include <vector>

namespace hsgsim::pipeline {

class OutputDir {
 public:
  //! Checks and creates DIR (InputError naming `--out`, the path and the reason).
  OutputDir(std::string path, std::vector<std::string> command_line);
  //! Writes status.toml with status = "incomplete".
  void mark_running();
  //! Writes the final status for the exit code; removes DIR again if the run created it,
  //! it failed, and nothing but status.toml is in it.
  void finish(int exit_code, const std::string& message);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void write_status(const std::string& status, int exit_code, const std::string& message) const;
  std::string path_;
  std::vector<std::string> command_;
  bool created_ = false, marked_ = false;
  std::string started_;
};

}  // namespace hsgsim::pipeline
