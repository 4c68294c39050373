//! Fuzz targets "vtk", "vtu", "vtm" and "flow_h5": a flow snapshot as `hsgsim compartments
//! SNAPSHOT` reads it (pipeline/run/run_compartments.cpp): read_vtk_snapshot or read_flow_h5,
//! then compartments::prepare_fields and build_network (BuildOptions' defaults). The input is
//! written to a scratch file of the target's extension (HSGSIM_FUZZ_FORMAT):
//!   vtk, vtu  the file itself;
//!   vtm       the .vtm, then the files of its blocks, each after a line
//!             "<!--hsgsim-fuzz-file-->", written as b1.vtu, b2.vtp, ... (the extension from
//!             the piece's VTKFile type: vtp PolyData, vtr RectilinearGrid, vts StructuredGrid,
//!             vti ImageData, else vtu) next to it, so that a .vtm can name them;
//!   flow_h5   the file itself, or, for an input that starts with 'S', a file built from a
//!             valid flow.h5 by the edits the rest of the input describes (h5_edit.hpp).
//! Acceptable, as run_compartments maps them to an InputError naming the file (exit 2): from
//! the reader, prepare_fields and build_network std::runtime_error (InputError among them) or
//! std::invalid_argument. Anything else, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "compartments/build.hpp"
#include "fuzz_support.hpp"
#include "h5_edit.hpp"
#include "pipeline/io/flow_output.hpp"
#include "pipeline/io/snapshot_vtk.hpp"

#ifndef HSGSIM_FUZZ_FORMAT
#error "HSGSIM_FUZZ_FORMAT: vtk, vtu, vtm or flow_h5"
#endif
#define HSGSIM_STR2(x) #x
#define HSGSIM_STR(x) HSGSIM_STR2(x)

namespace {
namespace fz = hsgsim::fuzz;
const std::string kFormat = HSGSIM_STR(HSGSIM_FUZZ_FORMAT);
const std::string kTarget = kFormat;

// the extension VTK's multiblock reader needs for a piece of this XML type
std::string piece_extension(const std::string& piece) {
  const std::size_t head = piece.find("<VTKFile");
  const std::string h = head == std::string::npos ? std::string() : piece.substr(head, 200);
  for (const auto& [type, ext] : std::vector<std::pair<std::string, std::string>>{
           {"\"PolyData\"", ".vtp"}, {"\"RectilinearGrid\"", ".vtr"}, {"\"StructuredGrid\"", ".vts"}, {"\"ImageData\"", ".vti"}})
    if (h.find(type) != std::string::npos) return ext;
  return ".vtu";
}

// the snapshot file(s) of an input; returns the path to read
std::string materialise(std::string_view in) {
  if (kFormat == "vtk" || kFormat == "vtu") return fz::write_file("s." + kFormat, in);
  if (kFormat == "flow_h5") {
    if (!in.empty() && in.front() == 'S') return fz::write_edited_h5(fz::H5Base::flow, in.substr(1), "s.h5");
    return fz::write_file("s.h5", in);
  }
  static const std::string kSep = "<!--hsgsim-fuzz-file-->\n";
  std::vector<std::string_view> parts;
  for (std::size_t p = 0;;) {
    const std::size_t s = in.find(kSep, p);
    parts.push_back(in.substr(p, s == std::string_view::npos ? std::string_view::npos : s - p));
    if (s == std::string_view::npos) break;
    p = s + kSep.size();
  }
  for (std::size_t k = 1; k < parts.size() && k <= 16; ++k) {
    const std::string piece(parts[k]);
    fz::write_file("b" + std::to_string(k) + piece_extension(piece), piece);
  }
  return fz::write_file("s.vtm", parts.front());
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fz::clear_scratch();
  const std::string path = materialise(fz::bytes(data, size));
  hsgsim::cfd::FlowField f;
  hsgsim::compartments::CellFields cf;
  try {
    std::vector<std::string> notes;
    f = kFormat == "flow_h5" ? hsgsim::pipeline::read_flow_h5(path) : hsgsim::pipeline::read_vtk_snapshot(path, {}, &notes);
    cf = hsgsim::compartments::prepare_fields(f, {});
  } catch (const std::runtime_error& e) {
    fz::outcome(kTarget.c_str(), std::string("rejected: ") + e.what());
    return 0;  // run_compartments: an InputError naming the file (InputError is one too)
  } catch (const std::invalid_argument& e) {
    fz::outcome(kTarget.c_str(), std::string("rejected: ") + e.what());
    return 0;  // the same
  } catch (...) {
    fz::finding(kTarget.c_str(), fz::current_exception());
  }
  try {
    const hsgsim::compartments::BuildResult r = hsgsim::compartments::build_network(f, cf, {});
    fz::outcome(kTarget.c_str(), "read " + std::to_string(f.cells()) + " cells, " + std::to_string(f.faces()) + " faces; " +
                                     std::to_string(r.network.size()) + " compartments");
  } catch (const std::invalid_argument& e) {
    fz::outcome(kTarget.c_str(), std::string("read, network rejected: ") + e.what());
    // run_compartments: an InputError naming the first snapshot
  } catch (const std::runtime_error& e) {
    fz::outcome(kTarget.c_str(), std::string("read, no network: ") + e.what());
    // run_compartments (since 5ee9905): "no compartments can be built from this flow field", exit 2
  } catch (...) {
    fz::finding(kTarget.c_str(), "build_network: " + fz::current_exception());
  }
  return 0;
}
