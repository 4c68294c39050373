#pragma once
//! \file tests/fuzz/h5_edit.hpp
//! Structure-aware inputs for the HDF5 readers. Flipping bytes of an HDF5 file mostly tests
//! libhdf5's own decoder; the readers' checks (shapes, lengths, types, NaN, negative counts,
//! huge declared sizes) are reached better by valid files with edited contents. A base file
//! (tests/fuzz/h5_base/: a flow.h5 and a checkpoint.h5 of a short hsgsim run) is read into a
//! list of datasets and attributes; the input is a program of edits on that list; the result
//! is written as a new, well-formed HDF5 file. Each edit takes its operands from the next
//! bytes (0 when the input has run out):
//!   op % 9: 0 set one value   1 set every value   2 resize one dimension   3 change the rank
//!           4 change the type   5 delete   6 copy under a new name   7 make a group of its name
//!           8 text of a string value
//! Values: NaN, +-inf, 0, -0, +-1, 0.5, 2, +-1e300, 1e-300, 2^31, -2^31 - 1, 2^63, or 8 raw bytes.
//! Sizes past 65536 values are declared without data (chunked, nothing written): a tiny file
//! that claims 2^40 values.
#include <string>
#include <string_view>

namespace hsgsim::fuzz {

enum class H5Base { flow, checkpoint };

//! The edited base written to scratch_dir()/name; returns the path.
std::string write_edited_h5(H5Base base, std::string_view program, const std::string& name);

}  // namespace hsgsim::fuzz
