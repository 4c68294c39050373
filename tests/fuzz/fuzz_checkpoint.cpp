//! Fuzz target "checkpoint": read_checkpoint_h5 (pipeline/io/checkpoint_h5.hpp), what
//! `hsgsim cfd CASE --restart DIR` reads first (pipeline/run/run_transient.cpp). The input is
//! the checkpoint file itself, or, for an input that starts with 'S', a file built from a
//! valid checkpoint.h5 by the edits the rest of the input describes (h5_edit.hpp).
//! Acceptable: success or std::runtime_error (run_transient turns it into an InputError
//! naming --restart DIR, exit 2). Anything else, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "h5_edit.hpp"
#include "pipeline/io/checkpoint_h5.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  namespace fz = hsgsim::fuzz;
  fz::clear_scratch();
  const std::string_view in = fz::bytes(data, size);
  const std::string path = !in.empty() && in.front() == 'S' ? fz::write_edited_h5(fz::H5Base::checkpoint, in.substr(1), "checkpoint.h5")
                                                           : fz::write_file("checkpoint.h5", in);
  try {
    const hsgsim::pipeline::Checkpoint c = hsgsim::pipeline::read_checkpoint_h5(path);
    fz::outcome("checkpoint", "read " + c.scene + " " + std::to_string(c.nx) + " x " + std::to_string(c.ny) + ", " +
                                  std::to_string(c.progress.history.size()) + " history rows");
  } catch (const std::runtime_error& e) {
    fz::outcome("checkpoint", std::string("rejected: ") + e.what());
    // run_transient: an InputError naming --restart DIR
  } catch (...) {
    fz::finding("checkpoint", fz::current_exception());
  }
  return 0;
}
