#include "pipeline/io/network_h5.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <stdexcept>

#include <fmt/format.h>

#include "pipeline/case/case.hpp"
#include "pipeline/io/h5.hpp"

namespace hsgsim::pipeline {

namespace {
// the innermost message of HDF5's error stack (the cause), else the exception's own
std::string h5_cause(const H5::Exception& e) {
  std::string cause;
  auto walk = [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
    if (n == 0 && err && err->desc) *static_cast<std::string*>(data) = err->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk, &cause);
  H5Eclear2(H5E_DEFAULT);
  const std::string m = cause.empty() ? e.getDetailMsg() : e.getDetailMsg() + ": " + cause;
  return m.size() > 160 ? m.substr(0, 160) + "..." : m;
}

// A 1-D (or K x K) dataset of numbers under /network, its shape checked before anything is
// allocated for it; `at` names it for an HDF5 exception's message.
std::vector<double> numbers(const std::string& path, const H5::Group& g, const std::string& name, std::size_t rows, std::size_t cols,
                            double limit, std::string& at, std::size_t* rows_out = nullptr) {
  at = "/network/" + name;
  auto fail = [&](const std::string& m) { throw InputError(fmt::format("{}: {} {}", path, at, m)); };
  if (!g.nameExists(name)) fail("is missing");
  if (g.childObjType(name) != H5O_TYPE_DATASET) fail("is not a dataset");
  const H5::DataSet d = g.openDataSet(name);
  if (d.getTypeClass() != H5T_FLOAT && d.getTypeClass() != H5T_INTEGER) fail("must hold numbers");
  const H5::DataSpace sp = d.getSpace();
  const int rank = sp.isSimple() ? sp.getSimpleExtentNdims() : -1;
  hsize_t dims[2] = {0, 0};
  if (rank == (cols ? 2 : 1)) sp.getSimpleExtentDims(dims);
  else fail(fmt::format("has {} dimensions; expected {}", rank, cols ? 2 : 1));
  if (rows && dims[0] != rows) fail(fmt::format("has {} rows; expected K = {} (from /network/volume)", dims[0], rows));
  if (cols && dims[1] != cols) fail(fmt::format("has {} columns; expected K = {} (from /network/volume)", dims[1], cols));
  const double n = static_cast<double>(dims[0]) * static_cast<double>(cols ? dims[1] : 1);
  if (n > limit) fail(fmt::format("declares {} values, more than a file of this size can hold", n));
  std::vector<double> v(static_cast<std::size_t>(n));
  if (!v.empty()) d.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  if (rows_out) *rows_out = static_cast<std::size_t>(dims[0]);
  return v;
}

std::vector<std::string> names(const std::string& path, const H5::Group& g, std::size_t K, std::string& at) {
  at = "/network/name";
  auto fail = [&](const std::string& m) { throw InputError(fmt::format("{}: {} {}", path, at, m)); };
  if (g.childObjType("name") != H5O_TYPE_DATASET) fail("is not a dataset");
  const H5::DataSet d = g.openDataSet("name");
  if (d.getTypeClass() != H5T_STRING) fail("must hold strings");
  const H5::DataSpace sp = d.getSpace();
  hsize_t n = 0;
  if (!sp.isSimple() || sp.getSimpleExtentNdims() != 1) fail("must be one-dimensional");
  sp.getSimpleExtentDims(&n);
  if (n != K) fail(fmt::format("has {} names; expected K = {} (from /network/volume)", n, K));
  std::vector<std::string> out;
  const H5::StrType file_type = d.getStrType();
  if (file_type.isVariableStr()) {
    const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
    std::vector<char*> p(K, nullptr);
    struct Free {  // HDF5 allocates each string with malloc
      std::vector<char*>& p;
      ~Free() {
        for (char* s : p) std::free(s);
      }
    } release{p};
    if (K) d.read(p.data(), t);
    for (char* s : p) out.emplace_back(s ? s : "");
  } else {
    const std::size_t w = file_type.getSize();
    if (w == 0 || w > 4096) fail(fmt::format("has strings of {} bytes; allowed: 1 to 4096", w));
    std::vector<char> buf(K * w);
    if (K) d.read(buf.data(), file_type);
    for (std::size_t k = 0; k < K; ++k) {
      std::string s(buf.data() + k * w, w);
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      out.push_back(s);
    }
  }
  return out;
}
}  // namespace

compartments::Network read_network_h5(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(fmt::format("{}: no such file", path));
  if (!fs::is_regular_file(path, ec)) throw InputError(fmt::format("{}: not a regular file", path));
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec || bytes == 0) throw InputError(fmt::format("{}: {}", path, ec ? "cannot be read: " + ec.message() : "the file is empty"));
  const double limit = std::min(1100.0 * static_cast<double>(bytes) + 1024.0, 4e9);  // values (compressed: zlib's 1032:1 at most)
  H5::Exception::dontPrint();
  compartments::Network n;
  std::string at = "/network";
  try {
    if (!H5::H5File::isHdf5(path)) throw InputError(fmt::format("{}: not an HDF5 file (a network.h5 written by hsgsim compartments is)", path));
    const H5::H5File f(path, H5F_ACC_RDONLY);
    if (!f.nameExists("network") || f.childObjType("network") != H5O_TYPE_GROUP)
      throw InputError(fmt::format("{}: the group /network is missing (not a network.h5 of hsgsim compartments)", path));
    const H5::Group g = f.openGroup("network");
    std::size_t K = 0;
    n.volume = numbers(path, g, "volume", 0, 0, limit, at, &K);
    if (K == 0) throw InputError(fmt::format("{}: /network/volume is empty; a network has at least one compartment", path));
    if (static_cast<double>(K) * static_cast<double>(K) > limit)
      throw InputError(fmt::format("{}: /network/volume: {} compartments need a {} x {} Q, more than a file of this size can hold", path, K, K, K));
    n.Q = numbers(path, g, "Q", K, K, limit, at);
    for (auto [name, dst] : {std::pair{"beta0", &n.beta0}, std::pair{"alpha_s", &n.alpha_s}, std::pair{"theta", &n.theta}}) {
      if (!g.nameExists(name)) {
        dst->assign(K, std::nan(""));  // not given
        continue;
      }
      *dst = numbers(path, g, name, K, 0, limit, at);
      for (std::size_t k = 0; k < K; ++k)
        if (std::isinf((*dst)[k])) throw InputError(fmt::format("{}: {} is {} at compartment {}; allowed: finite (or NaN: not given)", path, at, (*dst)[k], k));
    }
    if (g.nameExists("name")) n.name = names(path, g, K, at);
    else
      for (std::size_t k = 0; k < K; ++k) n.name.push_back(fmt::format("c{}", k));
  } catch (const H5::Exception& e) {
    throw InputError(fmt::format("{}: cannot read {} ({}): not a network.h5 of hsgsim compartments, or truncated", path, at, h5_cause(e)));
  } catch (const std::bad_alloc&) {
    throw InputError(fmt::format("{}: not enough memory to read {}", path, at));
  }
  try {
    n.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  return n;
}

}  // namespace hsgsim::pipeline
