//! The standalone driver of a fuzz target: feeds LLVMFuzzerTestOneInput every file of the
//! folders (or the files) on its command line, in name order, the way libFuzzer replays a
//! corpus - without libFuzzer, so that any compiler builds it and ctest runs the corpora and
//! the regressions as ordinary tests (label fuzz). A finding aborts inside the target, which
//! fails the test with the file's name printed just before. Also fails on an input slower than
//! --max-seconds (default 10: the campaigns' hang limit) and when no file was given at all.
//! --if-exists=DIR names a folder that may be missing (a target's regressions, before any).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  double max_seconds = 10.0;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--max-seconds=", 0) == 0) {
      max_seconds = std::stod(a.substr(14));
      continue;
    }
    const bool optional = a.rfind("--if-exists=", 0) == 0;
    const std::string dir = optional ? a.substr(12) : a;
    if (optional && !fs::exists(dir)) {
      std::fprintf(stderr, "replay: %s: none yet\n", dir.c_str());
    } else if (fs::is_directory(dir)) {
      std::vector<fs::path> in;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().filename().string().front() != '.') in.push_back(e.path());
      std::sort(in.begin(), in.end());
      files.insert(files.end(), in.begin(), in.end());
    } else if (fs::is_regular_file(dir)) {
      files.emplace_back(dir);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or folder\n", a.c_str());
      return 1;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "replay: no input files (usage: %s [--max-seconds=S] [--if-exists=DIR] DIR|FILE...)\n", argv[0]);
    return 1;
  }
  double slowest = 0.0;
  std::string slowest_file;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "replay: %s (%zu bytes)\n", f.string().c_str(), bytes.size());
    const auto t0 = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > slowest) {
      slowest = s;
      slowest_file = f.string();
    }
    if (s > max_seconds) {
      std::fprintf(stderr, "replay: %s took %.1f s, more than %.1f s: a hang\n", f.string().c_str(), s, max_seconds);
      return 1;
    }
  }
  std::printf("replay: %zu inputs, no finding; slowest %.3f s (%s)\n", files.size(), slowest, slowest_file.c_str());
  return 0;
}
