#pragma once
//! \file pipeline/io/atomic.hpp
//! Outputs are written under a temporary name and renamed when complete, so a failed run
//! never leaves a file that looks finished. Every failure to write (a full disk, a
//! directory gone, an HDF5 error) becomes a std::filesystem::filesystem_error naming the
//! path, which the command line reports as "cannot write PATH: reason" (exit 2).
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <H5Cpp.h>

namespace hsgsim::pipeline {

//! Writes to path + ".tmp" through `write`, then renames onto path (the temporary is
//! removed if `write` throws).
template <class F>
void write_atomically(const std::string& path, F&& write) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  try {
    write(tmp);
  } catch (const H5::Exception& e) {
    std::filesystem::remove(tmp, ec);
    throw std::filesystem::filesystem_error("cannot write (HDF5: " + e.getDetailMsg() + ")", path,
                                            std::make_error_code(std::errc::io_error));
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    throw std::filesystem::filesystem_error("cannot move the finished file into place", path, ec);
  }
}

//! A text file (CSV), written atomically.
inline void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  write_atomically(path.string(), [&](const std::string& f) {
    std::ofstream o(f, std::ios::binary);
    o << text;
    o.close();
    if (!o) throw std::filesystem::filesystem_error("cannot write", f, std::error_code(errno ? errno : EIO, std::generic_category()));
  });
}

}  // namespace hsgsim::pipeline
