#pragma once
//! \file pipeline/io/h5.hpp
//! Small helpers over the HDF5 C++ API for the writers and readers.
#include <string>
#include <vector>

#include <H5Cpp.h>

namespace hsgsim::pipeline::h5 {

void write(H5::Group& g, const std::string& name, const std::vector<double>& data, const std::vector<hsize_t>& dims,
           const std::string& unit = "");
void write_ints(H5::Group& g, const std::string& name, const std::vector<int>& data);
void write_strings(H5::Group& g, const std::string& name, const std::vector<std::string>& data);
void attribute(H5::H5Object& o, const std::string& name, const std::string& value);
//! A text of any length (a case file) as a scalar string dataset: HDF5 attributes are
//! limited to 64 KiB in the object header, datasets are not.
void write_text(H5::Group& g, const std::string& name, const std::string& value);
//! The text written by write_text; files of earlier versions kept it as an attribute of the
//! same name, which is read too. Throws H5::Exception when neither exists.
std::string read_text(const H5::Group& g, const std::string& name);
//! One string attribute of `o`, read without trusting the file: std::runtime_error naming
//! it when it is not a string, not a single element, or a variable-length string that was
//! never written (H5Cpp's own read dereferences that NULL).
std::string read_string_attribute(const H5::H5Object& o, const std::string& name);
std::vector<double> read(const H5::Group& g, const std::string& name, std::vector<hsize_t>* dims = nullptr);
std::vector<std::string> read_strings(const H5::Group& g, const std::string& name);

}  // namespace hsgsim::pipeline::h5
