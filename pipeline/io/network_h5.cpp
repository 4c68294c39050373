#include "pipeline/io/network_h5.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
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

// libhdf5 (1.10) copies a variable-length string out of the file's global heap without
// checking the heap: a corrupt heap reference is read out of bounds (a segfault). So every
// reference of /network/name is checked here first, against the heap collection it names, as
// HDF5 decodes it: the dataset's raw elements (length, heap address, object index), the
// collection's "GCOL" header and size, its objects, the object's size against the length.
void check_heap_refs(const std::string& path, const H5::H5File& f, const H5::DataSet& d, std::size_t K, std::uintmax_t bytes,
                     const std::function<void(const std::string&)>& fail) {
  if (K == 0) return;
  std::size_t sa = 8, ss = 8;
  const H5::FileCreatPropList fc = f.getCreatePlist();
  fc.getSizes(sa, ss);
  const std::uint64_t base = fc.getUserblock();
  if (sa > 8 || ss > 8 || sa == 0 || ss == 0) fail(fmt::format("the file's addresses of {} and sizes of {} bytes are not supported", sa, ss));
  if (d.getCreatePlist().getLayout() != H5D_CONTIGUOUS) fail("must be stored contiguously (as hsgsim writes it) to be checked");
  const haddr_t raw = d.getOffset();
  const std::size_t elem = 4 + sa + 4;
  if (raw == HADDR_UNDEF || base + raw > bytes || static_cast<double>(K) * static_cast<double>(elem) > static_cast<double>(bytes - base - raw))
    fail("its data lie outside the file");
  std::ifstream in(path, std::ios::binary);
  auto read = [&](std::uint64_t at, std::size_t n) {
    std::vector<unsigned char> b(n);
    if (at > bytes || n > bytes - at) return std::vector<unsigned char>();
    in.clear();
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in.gcount()) == n ? b : std::vector<unsigned char>();
  };
  auto le = [](const unsigned char* p, std::size_t n) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
    return v;
  };
  const auto elems = read(base + raw, K * elem);
  if (elems.empty()) fail("its data lie outside the file");
  std::map<std::uint64_t, std::map<std::uint64_t, std::uint64_t>> heaps;  // collection address -> object index -> size
  for (std::size_t k = 0; k < K; ++k) {
    const unsigned char* e = elems.data() + k * elem;
    const std::uint64_t len = le(e, 4), addr = le(e + 4, sa), idx = le(e + 4 + sa, 4);
    if (len == 0) continue;
    auto it = heaps.find(addr);
    if (it == heaps.end()) {
      const std::size_t hdr = 8 + ss, objhdr = 8 + ss;
      const auto h = read(base + addr, hdr);
      if (h.empty() || std::memcmp(h.data(), "GCOL", 4) != 0 || h[4] != 1)
        fail(fmt::format("name {} refers to a global heap at byte {} that is not one", k, addr));
      const std::uint64_t size = le(h.data() + 8, ss);
      if (size < hdr || size > bytes - base - addr) fail(fmt::format("name {}: the global heap at byte {} has size {}; the file ends before", k, addr, size));
      const auto c = read(base + addr, static_cast<std::size_t>(size));
      if (c.empty()) fail(fmt::format("name {}: the global heap at byte {} cannot be read", k, addr));
      std::map<std::uint64_t, std::uint64_t> objs;
      for (std::uint64_t p = hdr; p < size;) {
        if (p + objhdr > size) break;  // free space at the end
        const std::uint64_t id = le(c.data() + p, 2), osize = le(c.data() + p + 8, ss);
        if (id == 0) break;  // the free-space object: the rest
        if (osize > size - p - objhdr) fail(fmt::format("name {}: object {} of the global heap at byte {} runs past its end", k, id, addr));
        objs[id] = osize;
        p += objhdr + ((osize + 7) / 8) * 8;
      }
      it = heaps.emplace(addr, std::move(objs)).first;
    }
    const auto o = it->second.find(idx);
    if (o == it->second.end()) fail(fmt::format("name {} refers to object {} of the global heap at byte {}, which it does not hold", k, idx, addr));
    if (o->second != len) fail(fmt::format("name {} is {} bytes long but its heap object holds {}", k, len, o->second));
  }
}

std::vector<std::string> names(const std::string& path, const H5::H5File& file, const H5::Group& g, std::size_t K, std::uintmax_t bytes,
                               std::string& at) {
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
    check_heap_refs(path, file, d, K, bytes, fail);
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
    for (auto [name, dst] : {std::pair{"beta0", &n.beta0}, std::pair{"alpha_s", &n.alpha_s}, std::pair{"theta", &n.theta}, std::pair{"beta0_rate", &n.beta0_rate}}) {
      if (!g.nameExists(name)) {
        dst->assign(K, std::nan(""));  // not given
        continue;
      }
      *dst = numbers(path, g, name, K, 0, limit, at);
      for (std::size_t k = 0; k < K; ++k)
        if (std::isinf((*dst)[k])) throw InputError(fmt::format("{}: {} is {} at compartment {}; allowed: finite (or NaN: not given)", path, at, (*dst)[k], k));
    }
    if (g.nameExists("name")) n.name = names(path, f, g, K, bytes, at);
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
