#include "pipeline/io/h5.hpp"

#include <cstdlib>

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

std::string read_text(const H5::Group& g, const std::string& name) {
  std::string v;
  if (g.nameExists(name)) {
    const H5::DataSet d = g.openDataSet(name);
    d.read(v, d.getStrType());
  } else {
    const H5::Attribute a = g.openAttribute(name);
    a.read(a.getStrType(), v);
  }
  while (!v.empty() && v.back() == '\0') v.pop_back();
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

std::vector<double> read(const H5::Group& g, const std::string& name, std::vector<hsize_t>* dims) {
  const H5::DataSet d = g.openDataSet(name);
  const H5::DataSpace s = d.getSpace();
  std::vector<hsize_t> dd(static_cast<std::size_t>(s.getSimpleExtentNdims()));
  s.getSimpleExtentDims(dd.data());
  std::size_t n = 1;
  for (auto v : dd) n *= v;
  std::vector<double> out(n);
  if (n) d.read(out.data(), H5::PredType::NATIVE_DOUBLE);
  if (dims) *dims = dd;
  return out;
}

std::vector<std::string> read_strings(const H5::Group& g, const std::string& name) {
  const H5::DataSet d = g.openDataSet(name);
  const H5::DataSpace s = d.getSpace();
  hsize_t n = 0;
  s.getSimpleExtentDims(&n);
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
