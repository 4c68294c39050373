#include "h5_edit.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "fuzz_support.hpp"

#ifndef HSGSIM_FUZZ_H5_BASE_DIR
#error "HSGSIM_FUZZ_H5_BASE_DIR: the folder of the base files (tests/fuzz/h5_base)"
#endif

namespace hsgsim::fuzz {

namespace {
namespace fs = std::filesystem;

enum class Type { f64, f32, i32, i64, u8, fixed_string, vlen_string };
constexpr int kTypes = 7;
constexpr std::size_t kMaxStored = 65536;  // values written; past it a size is declared only

// One dataset (owner empty) or one attribute (of the object `owner`, "/" for the root).
struct Node {
  std::string path;   // dataset: "/mesh/cell_volume"; attribute: its name
  std::string owner;  // attribute: the object it belongs to
  Type type = Type::f64;
  std::vector<hsize_t> dims;  // empty: a scalar
  std::vector<double> num;    // numeric values
  std::vector<std::string> text;  // string values
  bool declared_only = false;     // chunked dataset without data (huge sizes)
  bool group = false;             // an empty group in place of the dataset
  [[nodiscard]] bool is_string() const { return type == Type::fixed_string || type == Type::vlen_string; }
  [[nodiscard]] double count() const {
    double n = 1;
    for (hsize_t d : dims) n *= static_cast<double>(d);
    return n;
  }
};

[[noreturn]] void base_error(const std::string& what) { finding("h5_edit", "the base file: " + what); }

Type type_of(hid_t t) {
  switch (H5Tget_class(t)) {
    case H5T_STRING: return H5Tis_variable_str(t) > 0 ? Type::vlen_string : Type::fixed_string;
    case H5T_INTEGER: return H5Tget_size(t) == 1 ? Type::u8 : H5Tget_size(t) <= 4 ? Type::i32 : Type::i64;
    default: return H5Tget_size(t) == 4 ? Type::f32 : Type::f64;
  }
}

// the values of a dataset or an attribute: read(mem type, buffer)
template <class Read>
void read_values(Node& n, hid_t file_type, hsize_t count, Read read) {
  if (!n.is_string()) {
    n.num.resize(count);
    if (count && read(H5T_NATIVE_DOUBLE, n.num.data()) < 0) base_error(n.path + ": values");
    return;
  }
  const hid_t mt = H5Tcopy(H5T_C_S1);
  if (n.type == Type::vlen_string) {
    H5Tset_size(mt, H5T_VARIABLE);
    std::vector<char*> p(count, nullptr);
    if (count && read(mt, p.data()) < 0) base_error(n.path + ": strings");
    for (char* c : p) {
      n.text.emplace_back(c ? c : "");
      std::free(c);
    }
  } else {
    const std::size_t len = H5Tget_size(file_type);
    H5Tset_size(mt, len);
    std::vector<char> buf(len * count);
    if (count && read(mt, buf.data()) < 0) base_error(n.path + ": strings");
    for (hsize_t i = 0; i < count; ++i) {
      std::string s(buf.data() + i * len, len);
      while (!s.empty() && s.back() == '\0') s.pop_back();
      n.text.push_back(s);
    }
  }
  H5Tclose(mt);
}

std::vector<hsize_t> dims_of(hid_t space) {
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(0, H5Sget_simple_extent_ndims(space))));
  if (!d.empty()) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return d;
}

herr_t on_attribute(hid_t obj, const char* name, const H5A_info_t*, void* op) {
  auto& out = *static_cast<std::vector<Node>*>(op);
  Node n;
  n.path = name;
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a), s = H5Aget_space(a);
  char owner[1024] = {0};
  H5Iget_name(obj, owner, sizeof owner);
  n.owner = owner;
  n.type = type_of(t);
  n.dims = dims_of(s);
  read_values(n, t, static_cast<hsize_t>(n.count()), [&](hid_t mt, void* buf) { return H5Aread(a, mt, buf); });
  H5Sclose(s);
  H5Tclose(t);
  H5Aclose(a);
  out.push_back(std::move(n));
  return 0;
}

herr_t on_link(hid_t file, const char* name, const H5L_info_t*, void* op) {
  auto& out = *static_cast<std::vector<Node>*>(op);
  const hid_t o = H5Oopen(file, name, H5P_DEFAULT);
  if (o < 0) base_error(std::string(name) + ": cannot open");
  if (H5Iget_type(o) == H5I_DATASET) {
    Node n;
    n.path = std::string("/") + name;
    const hid_t t = H5Dget_type(o), s = H5Dget_space(o);
    n.type = type_of(t);
    n.dims = dims_of(s);
    read_values(n, t, static_cast<hsize_t>(n.count()), [&](hid_t mt, void* buf) { return H5Dread(o, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
    H5Sclose(s);
    H5Tclose(t);
    out.push_back(std::move(n));
  }
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, nullptr, on_attribute, op);
  H5Oclose(o);
  return 0;
}

std::vector<Node> read_base(const std::string& path) {
  std::vector<Node> nodes;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) base_error(path + ": cannot open");
  const hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  H5Aiterate2(root, H5_INDEX_NAME, H5_ITER_INC, nullptr, on_attribute, &nodes);
  H5Gclose(root);
  if (H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, on_link, &nodes) < 0) base_error(path + ": cannot walk");
  H5Fclose(f);
  if (nodes.empty()) base_error(path + ": nothing in it");
  return nodes;
}

const std::vector<Node>& base(H5Base b) {
  static const std::vector<Node> flow = read_base(fs::path(HSGSIM_FUZZ_H5_BASE_DIR) / "flow.h5");
  static const std::vector<Node> checkpoint = read_base(fs::path(HSGSIM_FUZZ_H5_BASE_DIR) / "checkpoint.h5");
  return b == H5Base::flow ? flow : checkpoint;
}

// the edit program's operands
class Bytes {
 public:
  explicit Bytes(std::string_view s) : s_(s) {}
  [[nodiscard]] bool done() const { return p_ >= s_.size(); }
  unsigned next() { return p_ < s_.size() ? static_cast<unsigned char>(s_[p_++]) : 0u; }
  unsigned next16() { return next() | next() << 8; }
  double value() {
    static const double kTable[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(), 0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e300, -1e300, 1e-300,
                                    2147483648.0, -2147483649.0, 9.3e18};
    const unsigned k = next() % 16;
    if (k < 15) return kTable[k];
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(next()) << (8 * i);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  hsize_t size(hsize_t now) {
    const unsigned k = next();
    if (k < 200) return k % 40;
    const hsize_t special[] = {0, 1, now > 0 ? now - 1 : 0, now + 1, 2 * now, hsize_t{1} << 20, hsize_t{1} << 32, hsize_t{1} << 40,
                               hsize_t{1} << 62};
    return special[(k - 200) % 9];
  }
  std::string text() {
    const unsigned n = next() % 64;
    std::string t;
    for (unsigned i = 0; i < n && !done(); ++i) t.push_back(static_cast<char>(next()));
    return t;
  }
  std::string name() {  // [a-z_0-9]{1,8}: a new dataset or group name
    static const char kChars[] = "abcdefghijklmnopqrstuvwxyz_0123456789";
    const unsigned n = 1 + next() % 8;
    std::string t;
    for (unsigned i = 0; i < n; ++i) t.push_back(kChars[next() % (sizeof kChars - 1)]);
    return t;
  }

 private:
  std::string_view s_;
  std::size_t p_ = 0;
};

// the values follow the declared size: cut, or repeated from the last (0 when none)
void fit(Node& n) {
  if (n.count() > static_cast<double>(kMaxStored)) {
    if (n.owner.empty()) {
      n.declared_only = true;
      n.num.clear();
      n.text.clear();
      return;
    }
    n.dims.assign(1, 1);  // an attribute has no chunks to leave unwritten: one value
  }
  n.declared_only = false;
  const auto k = static_cast<std::size_t>(n.count());
  if (n.is_string()) n.text.resize(k, n.text.empty() ? std::string() : n.text.back());
  else n.num.resize(k, n.num.empty() ? 0.0 : n.num.back());
}

void retype(Node& n, Type t) {
  if (n.is_string() && !(t == Type::fixed_string || t == Type::vlen_string)) {
    for (const auto& s : n.text) n.num.push_back(std::strtod(s.c_str(), nullptr));
    n.text.clear();
  } else if (!n.is_string() && (t == Type::fixed_string || t == Type::vlen_string)) {
    for (double v : n.num) n.text.push_back(fmt::format("{}", v));
    n.num.clear();
  }
  n.type = t;
}

void edit(std::vector<Node>& nodes, Bytes& in) {
  for (int steps = 0; !in.done() && steps < 64 && !nodes.empty(); ++steps) {
    const unsigned op = in.next() % 9;
    Node& n = nodes[in.next16() % nodes.size()];
    switch (op) {
      case 0:
        if (n.is_string() && !n.text.empty()) n.text[in.next16() % n.text.size()] = in.text();
        else if (!n.num.empty()) n.num[in.next16() % n.num.size()] = in.value();
        break;
      case 1: {
        const double v = in.value();
        std::fill(n.num.begin(), n.num.end(), v);
        break;
      }
      case 2:
        if (n.dims.empty()) n.dims.push_back(1);
        {
          hsize_t& d = n.dims[in.next() % n.dims.size()];
          d = in.size(d);
        }
        fit(n);
        break;
      case 3: {
        const auto total = static_cast<hsize_t>(std::min(n.count(), 1e18));
        const unsigned r = in.next() % 4;
        const bool lead = in.next() & 1;
        n.dims.assign(r, 1);
        if (r > 0) n.dims[lead ? 0 : r - 1] = total;
        fit(n);
        break;
      }
      case 4: retype(n, static_cast<Type>(in.next() % kTypes)); break;
      case 5: nodes.erase(nodes.begin() + (&n - nodes.data())); break;
      case 6: {
        Node c = n;
        const std::string name = in.name();
        if (c.owner.empty()) c.path = fs::path(c.path).parent_path().string() + (fs::path(c.path).parent_path() == "/" ? "" : "/") + name;
        else c.path = name;
        nodes.push_back(std::move(c));
        break;
      }
      case 7:
        if (n.owner.empty()) n.group = true;
        break;
      case 8:
        if (!n.is_string()) retype(n, Type::fixed_string);
        if (n.text.empty()) {
          n.dims.clear();
          n.text.emplace_back();
        }
        n.text[in.next16() % n.text.size()] = in.text();
        break;
    }
  }
}

hid_t file_type(const Node& n) {
  switch (n.type) {
    case Type::f64: return H5Tcopy(H5T_IEEE_F64LE);
    case Type::f32: return H5Tcopy(H5T_IEEE_F32LE);
    case Type::i32: return H5Tcopy(H5T_STD_I32LE);
    case Type::i64: return H5Tcopy(H5T_STD_I64LE);
    case Type::u8: return H5Tcopy(H5T_STD_U8LE);
    case Type::vlen_string: {
      const hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, H5T_VARIABLE);
      return t;
    }
    case Type::fixed_string: {
      std::size_t len = 1;
      for (const auto& s : n.text) len = std::max(len, s.size());
      const hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, len);
      return t;
    }
  }
  return H5Tcopy(H5T_IEEE_F64LE);
}

// writes one node; a node HDF5 refuses (a name taken, a size past its limits) is left out
void write_node(hid_t file, const Node& n) {
  const hid_t t = file_type(n);
  const hid_t space = n.dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(n.dims.size()), n.dims.data(), nullptr);
  std::vector<const char*> vlen;
  std::vector<char> fixed;
  const void* buf = n.num.data();
  hid_t mt = H5Tcopy(H5T_NATIVE_DOUBLE);
  if (n.is_string()) {
    H5Tclose(mt);
    mt = H5Tcopy(t);
    if (n.type == Type::vlen_string) {
      for (const auto& s : n.text) vlen.push_back(s.c_str());
      buf = vlen.data();
    } else {
      const std::size_t len = H5Tget_size(t);
      fixed.assign(len * n.text.size(), '\0');
      for (std::size_t i = 0; i < n.text.size(); ++i) std::memcpy(fixed.data() + i * len, n.text[i].data(), n.text[i].size());
      buf = fixed.data();
    }
  }
  const bool has_data = !n.declared_only && (n.is_string() ? !n.text.empty() : !n.num.empty());
  if (!n.owner.empty()) {
    const hid_t obj = H5Oopen(file, n.owner.c_str(), H5P_DEFAULT);
    if (obj >= 0) {
      if (H5Aexists(obj, n.path.c_str()) > 0) H5Adelete(obj, n.path.c_str());
      const hid_t a = H5Acreate2(obj, n.path.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) {
        if (has_data) H5Awrite(a, mt, buf);
        H5Aclose(a);
      }
      H5Oclose(obj);
    }
  } else {
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    if (n.group) {
      const hid_t g = H5Gcreate2(file, n.path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
      if (g >= 0) H5Gclose(g);
    } else {
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      if (n.declared_only) {
        std::vector<hsize_t> chunk(n.dims.size());
        for (std::size_t i = 0; i < chunk.size(); ++i) chunk[i] = std::clamp<hsize_t>(n.dims[i], 1, 64);
        if (!chunk.empty()) H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
      }
      if (H5Lexists(file, n.path.c_str(), H5P_DEFAULT) <= 0) {
        const hid_t d = H5Dcreate2(file, n.path.c_str(), t, space, lcpl, dcpl, H5P_DEFAULT);
        if (d >= 0) {
          if (has_data) H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
          H5Dclose(d);
        }
      }
      H5Pclose(dcpl);
    }
    H5Pclose(lcpl);
  }
  H5Tclose(mt);
  H5Sclose(space);
  H5Tclose(t);
}
}  // namespace

std::string write_edited_h5(H5Base b, std::string_view program, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::vector<Node> nodes = base(b);
  Bytes in(program);
  edit(nodes, in);
  const std::string path = (fs::path(scratch_dir()) / name).string();
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) finding("h5_edit", "cannot create " + path);
  // datasets (and groups) first, then the attributes of the objects they made
  for (const Node& n : nodes)
    if (n.owner.empty()) write_node(f, n);
  for (const Node& n : nodes)
    if (!n.owner.empty()) write_node(f, n);
  H5Fclose(f);
  return path;
}

}  // namespace hsgsim::fuzz
