#include "pipeline/io/h5.hpp"

#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <stdexcept>
#include <string>

namespace hsgsim::pipeline::h5 {

void attribute(H5::H5Object& o, const std::string& name, const std::string& value) {
  const H5::StrType t(H5::PredType::C_S1, value.empty() ? 1 : value.size());
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR));
  a.write(t, value.empty() ? std::string(" ") : value);
}

void write_text(H5::Group& g, const std::string& name, const std::string& value) {
  const H5::StrType t(H5::PredType::C_S1, value.empty() ? 1 : value.size());
  H5::DataSet d = g.createDataSet(name, t, H5::DataSpace(H5S_SCALAR));
  d.write(value.empty() ? std::string(" ") : value, t);
}

namespace {
// A variable-length string read through a char* (refusing NULL: never written), or a fixed
// one of its declared size, from a DataSet or an Attribute.
template <class Obj>
void read_raw(const Obj& o, const H5::DataType& t, void* buf) {
  if constexpr (std::is_same_v<Obj, H5::DataSet>) o.read(buf, t);
  else o.read(t, buf);
}

template <class Obj>
std::string read_one_string(const Obj& o, const std::string& name, const char* what) {
  if (o.getTypeClass() != H5T_STRING) throw std::runtime_error(name + ": not a string " + what);
  if (o.getSpace().getSimpleExtentNpoints() != 1) throw std::runtime_error(name + ": not a single string");
  const H5::StrType t = o.getStrType();
  std::string v;
  if (t.isVariableStr()) {
    char* p = nullptr;
    read_raw(o, t, static_cast<void*>(&p));
    if (!p) throw std::runtime_error(name + ": a string that was never written");
    v = p;
    H5free_memory(p);
  } else {
    std::vector<char> b(t.getSize() + 1, '\0');
    read_raw(o, t, static_cast<void*>(b.data()));
    v.assign(b.data(), std::strlen(b.data()));
  }
  return v;
}
}  // namespace

std::string read_string_attribute(const H5::H5Object& o, const std::string& name) {
  const H5::Attribute a = o.openAttribute(name);
  return read_one_string(a, name, "attribute");
}

std::string read_text(const H5::Group& g, const std::string& name) {
  std::string v;
  if (g.nameExists(name)) {
    if (g.childObjType(name) != H5O_TYPE_DATASET) throw std::runtime_error(name + ": not a dataset");
    const H5::DataSet d = g.openDataSet(name);
    if (d.getTypeClass() == H5T_STRING && !d.getStrType().isVariableStr() && d.getStrType().getSize() > d.getStorageSize() + (std::size_t{1} << 20))
      throw std::runtime_error(name + ": declares a string of " + std::to_string(d.getStrType().getSize()) + " bytes that the file does not store");
    v = read_one_string(d, name, "dataset");
  } else {
    v = read_string_attribute(g, name);
  }
  return v == " " ? std::string() : v;
}

void write(H5::Group& g, const std::string& name, const std::vector<double>& data, const std::vector<hsize_t>& dims,
           const std::string& unit) {
  const H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DataSet d = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
  if (!data.empty()) d.write(data.data(), H5::PredType::NATIVE_DOUBLE);
  if (!unit.empty()) attribute(d, "unit", unit);
}

void write_ints(H5::Group& g, const std::string& name, const std::vector<int>& data) {
  const hsize_t n = data.size();
  const H5::DataSpace space(1, &n);
  H5::DataSet d = g.createDataSet(name, H5::PredType::NATIVE_INT, space);
  if (!data.empty()) d.write(data.data(), H5::PredType::NATIVE_INT);
}

void write_strings(H5::Group& g, const std::string& name, const std::vector<std::string>& data) {
  const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t n = data.size();
  const H5::DataSpace space(1, &n);
  H5::DataSet d = g.createDataSet(name, t, space);
  std::vector<const char*> p;
  for (const auto& s : data) p.push_back(s.c_str());
  if (!p.empty()) d.write(p.data(), t);
}

namespace {
// The element count of a dataset, refused (std::runtime_error naming it) when its rank is
// not `rank` (-1: any) or when it declares more values than the file stores: hsgsim writes
// contiguous, uncompressed datasets, so a declared extent beyond the stored bytes is a
// damaged or hostile file, and allocating it would exhaust memory.
std::size_t checked_count(const H5::DataSet& d, const std::string& name, int rank, std::size_t value_size, std::vector<hsize_t>* dims) {
  const H5::DataSpace s = d.getSpace();
  const int nd = s.getSimpleExtentNdims();
  if (nd < 0 || nd > 8 || (rank >= 0 && nd != rank))
    throw std::runtime_error(name + ": a dataset of rank " + std::to_string(nd) + (rank >= 0 ? ", expected " + std::to_string(rank) : ""));
  std::vector<hsize_t> dd(static_cast<std::size_t>(nd));
  if (nd > 0) s.getSimpleExtentDims(dd.data());
  std::size_t n = 1;
  for (const hsize_t v : dd) {
    if (v != 0 && n > (std::size_t{1} << 40) / v) throw std::runtime_error(name + ": the declared extent is too large");
    n *= static_cast<std::size_t>(v);
  }
  const hsize_t stored = d.getStorageSize();
  if (n > 0 && n * value_size > stored + (std::size_t{1} << 20))
    throw std::runtime_error(name + ": declares " + std::to_string(n) + " values but the file stores only " + std::to_string(stored) +
                             " bytes of it");
  if (dims) *dims = dd;
  return n;
}
}  // namespace

std::vector<double> read(const H5::Group& g, const std::string& name, std::vector<hsize_t>* dims) {
  const H5::DataSet d = g.openDataSet(name);
  if (d.getTypeClass() != H5T_FLOAT && d.getTypeClass() != H5T_INTEGER) throw std::runtime_error(name + ": not a numeric dataset");
  std::vector<hsize_t> dd;
  const std::size_t n = checked_count(d, name, -1, d.getDataType().getSize(), &dd);
  std::vector<double> out(n);
  if (n) d.read(out.data(), H5::PredType::NATIVE_DOUBLE);
  if (dims) *dims = dd;
  return out;
}

std::vector<std::string> read_strings(const H5::Group& g, const std::string& name) {
  const H5::DataSet d = g.openDataSet(name);
  if (d.getTypeClass() != H5T_STRING) throw std::runtime_error(name + ": not a string dataset");
  // variable-length strings store 16 bytes per value in the dataset itself
  const hsize_t n = checked_count(d, name, 1, 1, nullptr);
  const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  std::vector<char*> p(n, nullptr);
  if (n) d.read(p.data(), t);
  std::vector<std::string> out;
  for (char* c : p) {
    out.emplace_back(c ? c : "");
    std::free(c);
  }
  return out;
}

}  // namespace hsgsim::pipeline::h5
