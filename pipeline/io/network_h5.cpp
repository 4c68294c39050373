#include "pipeline/io/network_h5.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "pipeline/io/h5.hpp"

namespace hsgsim::pipeline {

compartments::Network read_network_h5(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(fmt::format("{}: no such file", path));
  H5::Exception::dontPrint();
  compartments::Network n;
  std::string at = "/network";
  try {
    const H5::H5File f(path, H5F_ACC_RDONLY);
    const H5::Group g = f.openGroup("network");
    at = "/network/volume";
    n.volume = h5::read(g, "volume");
    const std::size_t K = n.volume.size();
    at = "/network/Q";
    std::vector<hsize_t> dims;
    n.Q = h5::read(g, "Q", &dims);
    if (dims.size() != 2 || dims[0] != K || dims[1] != K)
      throw std::runtime_error(fmt::format("{}: /network/Q must be {} x {} (K from /network/volume)", path, K, K));
    const std::vector<double> nan(K, std::nan(""));
    for (auto [name, dst] : {std::pair{"beta0", &n.beta0}, std::pair{"alpha_s", &n.alpha_s}, std::pair{"theta", &n.theta}}) {
      at = std::string("/network/") + name;
      *dst = g.nameExists(name) ? h5::read(g, name) : nan;
      if (dst->size() != K) throw std::runtime_error(fmt::format("{}: {} has {} entries, expected {}", path, at, dst->size(), K));
    }
    if (g.nameExists("name")) {
      at = "/network/name";
      const H5::DataSet d = g.openDataSet("name");
      const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
      std::vector<char*> p(K, nullptr);
      d.read(p.data(), t);
      for (char* s : p) {
        n.name.emplace_back(s ? s : "");
        std::free(s);
      }
    } else {
      for (std::size_t k = 0; k < K; ++k) n.name.push_back(fmt::format("c{}", k));
    }
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot read {} ({})", path, at, e.getDetailMsg()));
  }
  try {
    n.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
  return n;
}

}  // namespace hsgsim::pipeline
