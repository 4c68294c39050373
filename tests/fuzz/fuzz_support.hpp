#pragma once
//! \file tests/fuzz/fuzz_support.hpp
//! What the fuzz targets share: a scratch directory per process for the files an input
//! becomes, and the verdict on an exception. An outcome the command line maps to exit 2 is
//! accepted; anything else (an exception it would report as "internal error", a type that is
//! not even a std::exception) is a finding: finding() prints it and aborts, so that libFuzzer
//! saves the input and the replay driver fails. See docs/fuzzing.md.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hsgsim::fuzz {

//! A directory of this process under the system's temporary directory ($TMPDIR), made on
//! first use and removed at a normal exit.
[[nodiscard]] const std::string& scratch_dir();
//! Empties scratch_dir(): every input starts without the files of the one before.
void clear_scratch();
//! Writes `bytes` to scratch_dir()/name, replacing it; returns the path.
std::string write_file(const std::string& name, std::string_view bytes);
//! The exception being handled (call inside a catch): its demangled type and what().
[[nodiscard]] std::string current_exception();
//! With HSGSIM_FUZZ_VERBOSE set, prints "<target>: <outcome>" to stderr (what a seed reaches).
void outcome(const char* target, const std::string& what);
//! Prints "<target>: finding: <what>" to stderr and aborts.
[[noreturn]] void finding(const char* target, const std::string& what);

inline std::string_view bytes(const uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace hsgsim::fuzz
