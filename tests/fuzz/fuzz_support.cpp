#include "fuzz_support.hpp"

#include <cxxabi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <typeinfo>

namespace hsgsim::fuzz {

namespace fs = std::filesystem;

namespace {
std::string demangle(const char* name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(abi::__cxa_demangle(name, nullptr, nullptr, &status), std::free);
  return status == 0 && d ? std::string(d.get()) : std::string(name);
}

void remove_scratch() {
  std::error_code ec;
  fs::remove_all(scratch_dir(), ec);
}
}  // namespace

const std::string& scratch_dir() {
  static const std::string dir = [] {
    const fs::path d = fs::temp_directory_path() / ("hsgsim_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d.string();
  }();
  // registered after `dir` is made, so it runs before `dir` is destroyed
  static const bool removed_at_exit = std::atexit(remove_scratch) == 0;
  (void)removed_at_exit;
  return dir;
}

void clear_scratch() {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(scratch_dir(), ec)) fs::remove_all(e.path(), ec);
}

std::string write_file(const std::string& name, std::string_view bytes) {
  const std::string path = (fs::path(scratch_dir()) / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) finding("fuzz_support", "cannot write the scratch file " + path);
  return path;
}

std::string current_exception() {
  const std::type_info* t = abi::__cxa_current_exception_type();
  const std::string type = t ? demangle(t->name()) : std::string("(no exception)");
  try {
    throw;
  } catch (const std::exception& e) {
    return type + ": " + e.what();
  } catch (...) {
    return type + " (not a std::exception)";
  }
}

void outcome(const char* target, const std::string& what) {
  static const bool verbose = std::getenv("HSGSIM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s: %s\n", target, what.substr(0, 300).c_str());
}

void finding(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: finding: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace hsgsim::fuzz
