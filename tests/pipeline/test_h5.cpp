// The HDF5 helpers refuse damaged or hostile datasets instead of trusting their headers.
#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/io/h5.hpp"

using namespace hsgsim::pipeline;
namespace fs = std::filesystem;

namespace {
std::string tmp_file(const std::string& name) {
  return (fs::temp_directory_path() / ("hsgsim_h5_" + name + "_" + std::to_string(::getpid()) + ".h5")).string();
}
std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(H5, ADeclaredExtentTheFileDoesNotStoreIsRefused) {
  const std::string p = tmp_file("extent");
  {
    H5::H5File f(p, H5F_ACC_TRUNC);
    H5::Group root = f.openGroup("/");
    const hsize_t huge = hsize_t{1} << 33;  // 8.6e9 doubles = 69 GB, never written (no storage)
    const H5::DataSpace space(1, &huge);
    (void)root.createDataSet("big", H5::PredType::NATIVE_DOUBLE, space);
    h5::write(root, "small", {1.0, 2.0, 3.0}, {3});
  }
  H5::H5File f(p, H5F_ACC_RDONLY);
  const H5::Group root = f.openGroup("/");
  const std::string m = what_of([&] { (void)h5::read(root, "big"); });
  EXPECT_NE(m.find("big: declares 8589934592 values but the file stores only 0 bytes"), std::string::npos) << m;
  std::vector<hsize_t> dims;
  EXPECT_EQ(h5::read(root, "small", &dims), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(dims, (std::vector<hsize_t>{3}));
  fs::remove(p);
}

TEST(H5, StringsOfTheWrongRankOrTypeAreRefused) {
  const std::string p = tmp_file("strings");
  {
    H5::H5File f(p, H5F_ACC_TRUNC);
    H5::Group root = f.openGroup("/");
    const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
    const hsize_t d2[2] = {2, 2};
    H5::DataSet d = root.createDataSet("names2d", t, H5::DataSpace(2, d2));
    const char* v[4] = {"a", "b", "c", "d"};
    d.write(v, t);
    h5::write(root, "numbers", {1.0}, {1});
    h5::write_strings(root, "names", {"x", "yz"});
    h5::write_text(root, "case", std::string(100000, 'c'));
  }
  H5::H5File f(p, H5F_ACC_RDONLY);
  const H5::Group root = f.openGroup("/");
  EXPECT_NE(what_of([&] { (void)h5::read_strings(root, "names2d"); }).find("names2d: a dataset of rank 2, expected 1"), std::string::npos);
  EXPECT_NE(what_of([&] { (void)h5::read_strings(root, "numbers"); }).find("numbers: not a string dataset"), std::string::npos);
  EXPECT_NE(what_of([&] { (void)h5::read(root, "names"); }).find("names: not a numeric dataset"), std::string::npos);
  EXPECT_EQ(h5::read_strings(root, "names"), (std::vector<std::string>{"x", "yz"}));
  EXPECT_EQ(h5::read_text(root, "case"), std::string(100000, 'c'));  // over the 64 KiB attribute limit
  fs::remove(p);
}
