#include "pipeline/run/run_compartments.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <fmt/format.h>

#include "compartments/build.hpp"
#include "pipeline/io/flow_output.hpp"
#include "pipeline/io/h5.hpp"
#include "pipeline/io/atomic.hpp"
#include "pipeline/report/plots.hpp"
#include "pipeline/io/snapshot_vtk.hpp"
#include "pipeline/run/beta0_keys.hpp"


namespace hsgsim::pipeline {

namespace {
namespace cp = hsgsim::compartments;

cp::BuildOptions options(const Case& c, const CompartmentsCommand& cmd) {
  cp::BuildOptions o;
  cp::PartitionOptions& p = o.partition;
  p.method = cmd.method ? *cmd.method : c.string("compartments.method");
  auto edges = [&](const std::string& key, std::vector<double>& out) {
    if (!c.has(key)) return;
    for (const auto& e : *c.root().at_path(key).as_array()) out.push_back(c.to_quantity(e, key, ""));
  };
  edges("compartments.beta0_edges", p.beta0_edges);
  edges("compartments.alpha_edges", p.alpha_edges);
  p.beta0_bins = static_cast<int>(c.integer("compartments.beta0_bins"));
  p.alpha_bins = static_cast<int>(c.integer("compartments.alpha_bins"));
  p.min_volume_fraction = c.real("compartments.min_volume_fraction");
  p.parts = static_cast<int>(c.integer("compartments.parts"));
  p.imbalance = c.real("compartments.imbalance");
  p.spread_tolerance = c.real("compartments.spread_tolerance");
  p.da_merge = c.real("compartments.da_merge");
  p.granule_diameter = c.has("compartments.granule_diameter") ? c.quantity("compartments.granule_diameter") : c.quantity("material.diameter");
  o.dispersion.enabled = c.string("compartments.dispersion") == "self-diffusion";
  o.dispersion.diameter = c.quantity("material.diameter");
  o.dispersion.restitution = c.real("material.restitution");
  o.dispersion.packing_limit = c.real("material.packing_limit");
  o.reconcile = c.string("compartments.reconcile") == "yes";
  return o;
}

void write_network_h5(const std::string& path, const cp::BuildResult& r, const cfd::FlowField& mesh, const cp::CellFields& f,
                      const std::string& method, const std::string& sources, const std::string& case_text, const std::string& case_effective, bool reconciled) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group g = file.createGroup("/network");
  const cp::Network& n = r.network;
  const auto K = static_cast<hsize_t>(n.size());
  h5::write(g, "volume", n.volume, {K}, "m3");
  h5::write(g, "alpha_s", n.alpha_s, {K}, "1");
  h5::write(g, "beta0", n.beta0, {K}, "m2.5/s");
  h5::write(g, "theta", n.theta, {K}, "m2/s2");
  if (!n.beta0_rate.empty()) h5::write(g, "beta0_rate", n.beta0_rate, {K}, "m2.5/s");
  h5::write(g, "Q", n.Q, {K, K}, "m3/s");
  h5::write_ints(g, "cell_compartment", n.cell_compartment);
  std::vector<double> centre;
  for (const auto& c : mesh.cell_centre) centre.insert(centre.end(), c.begin(), c.end());
  H5::Group cells = file.createGroup("/cells");
  h5::write(cells, "centre", centre, {static_cast<hsize_t>(mesh.cells()), 3}, "m");
  h5::write(cells, "volume", f.volume, {static_cast<hsize_t>(mesh.cells())}, "m3");
  h5::write(cells, "alpha_s", f.alpha, {static_cast<hsize_t>(mesh.cells())}, "1");
  h5::write(cells, "beta0", f.beta0, {static_cast<hsize_t>(mesh.cells())}, "m2.5/s");
  h5::write_strings(g, "name", n.name);
  std::vector<double> tau, da, spread;
  for (const auto& c : r.report) {
    tau.push_back(c.residence_time);
    da.push_back(c.damkohler);
    spread.push_back(c.beta0_spread);
  }
  h5::write(g, "residence_time", tau, {K}, "s");
  h5::write(g, "damkohler", da, {K}, "1");
  h5::write(g, "beta0_spread", spread, {K}, "decades");
  h5::write(g, "imbalance_before", {r.imbalance_before}, {1}, "1");
  h5::write(g, "imbalance_after", {r.imbalance_after}, {1}, "1");
  h5::attribute(g, "Q", reconciled ? "solids volumetric flux k -> l (row k = flows out of k), reconciled so that every compartment balances"
                                    : "solids volumetric flux k -> l (row k = flows out of k), as summed from the faces (not reconciled)");
  h5::attribute(g, "method", method);
  h5::attribute(g, "snapshots", sources);
  h5::attribute(g, "notes", fmt::format("{}", fmt::join(r.notes, "; ")));
  H5::Group root = file.openGroup("/");
  h5::write_text(root, "case", case_text);
  h5::write_text(root, "case_effective", case_effective);
}


// compartment ids per cell: hsgsim's 1D Couette as its ring (annular) or strip (plane), other
// meshes as the cell centres with the fields
void write_compartments_vtu(const std::string& path, const cfd::FlowField& mesh, const cp::BuildResult& r, bool one_d) {
  if (one_d) {
    cfd::FlowField view = mesh;
    std::vector<double> id(r.network.cell_compartment.begin(), r.network.cell_compartment.end());
    view.scalars["compartment"] = id;
    const auto g = mesh.attributes.find("geometry");
    write_flow_vtu(path, view, g == mesh.attributes.end() || g->second.rfind("annular", 0) == 0);
    return;
  }
  vtkNew<vtkPoints> pts;
  vtkNew<vtkUnstructuredGrid> grid;
  for (const auto& c : mesh.cell_centre) pts->InsertNextPoint(c[0], c[1], c[2]);
  grid->SetPoints(pts);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(mesh.cells()); ++i) grid->InsertNextCell(VTK_VERTEX, 1, &i);
  vtkNew<vtkIntArray> id;
  id->SetName("compartment");
  for (int v : r.network.cell_compartment) id->InsertNextValue(v);
  grid->GetCellData()->AddArray(id);
  for (const auto& [name, v] : mesh.scalars) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    for (double x : v) a->InsertNextValue(x);
    grid->GetCellData()->AddArray(a);
  }
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  if (w->Write() != 1) throw std::runtime_error("VTK could not write " + path);
}
}  // namespace

int run_compartments(const Case& c, const CompartmentsCommand& cmd_in, const RunOptions& opt) {
  CompartmentsCommand cmd = cmd_in;
  for (const char* t : {"alpha_s", "U_s", "Theta", "beta0"}) {  // the case's names; --field wins
    const std::string key = std::string("compartments.fields.") + t;
    if (c.has(key) && !cmd.rename.count(t)) cmd.rename[t] = c.string(key);
  }
  if (cmd.snapshots.empty() && !cmd.flow) throw InputError("hsgsim compartments: give at least one snapshot (flow.h5, .vtu, .vtr, .vtm, .vtk)");
  const auto t0 = std::chrono::steady_clock::now();
  cp::BuildOptions o = options(c, cmd);
  cp::Derivation d;
  d.packing_limit = c.real("material.packing_limit");
  d.density = c.quantity("material.density");
  d.diameter = c.quantity("material.diameter");
  const Beta0Keys b0 = beta0_keys(c, "compartments.efficiency", "compartments.mean_mass");
  d.psi = b0.psi;
  if (b0.mean_mass) d.mean_mass = *b0.mean_mass;
  d.rederive = b0.given;
  // read and prepare every snapshot (same mesh); errors name the file
  std::vector<cp::CellFields> fields;
  cfd::FlowField mesh;
  std::vector<std::string> notes;
  if (cmd.flow) {
    try {
      fields.push_back(cp::prepare_fields(*cmd.flow, d));
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{}: {}", cmd.flow_label, e.what()));
    }
    mesh = *cmd.flow;
  }
  for (const auto& path : cmd.snapshots) {
    cfd::FlowField f;
    try {
      const std::string ext = std::filesystem::path(path).extension().string();
      f = ext == ".h5" ? read_flow_h5(path) : read_vtk_snapshot(path, cmd.rename, &notes);
      if (ext == ".h5") {
        for (const auto& [target, source] : cmd.rename)
          if (source != target) {
            if (auto it = f.scalars.find(source); it != f.scalars.end()) f.scalars[target] = it->second;
            else if (auto iv = f.vectors.find(source); iv != f.vectors.end()) f.vectors[target] = iv->second;
            else throw std::runtime_error(fmt::format("field '{}' (mapped to {}) is not in the file", source, target));
          }
      }
      fields.push_back(cp::prepare_fields(f, d));
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: {}", path, e.what()));
    } catch (const std::runtime_error& e) {
      const std::string w = e.what();
      throw InputError(w.rfind(path, 0) == 0 ? w : fmt::format("{}: {}", path, w));
    }
    if (mesh.cells() == 0) {
      mesh = f;
    } else if (f.cells() != mesh.cells() || f.faces() != mesh.faces()) {
      throw InputError(fmt::format("{}: {} cells and {} faces; the first snapshot has {} and {} (a time series needs one mesh)", path,
                                   f.cells(), f.faces(), mesh.cells(), mesh.faces()));
    }
  }
  const bool one_d = mesh.scene == "couette" && mesh.faces() == mesh.cells() + 1;  // hsgsim's 1D Couette
  const std::string first = cmd.flow ? cmd.flow_label : cmd.snapshots.front();  // names the flow in messages
  const cp::CellFields f = fields.size() == 1 ? fields.front() : cp::average(fields);
  cp::BuildResult r;
  try {
    r = cp::build_network(mesh, f, o);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", first, e.what()));
  } catch (const std::runtime_error& e) {
    // e.g. the flow reconciliation cannot factorise the flow graph of a snapshot whose face
    // fluxes are extreme (found by fuzzing): the snapshot's data, not a bug
    throw InputError(fmt::format("{}: no compartments can be built from this flow field: {}", first, e.what()));
  }
  r.notes.insert(r.notes.end(), notes.begin(), notes.end());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // outputs
  std::filesystem::create_directories(opt.out_dir);
  const std::filesystem::path dir(opt.out_dir);
  const std::string sources = cmd.flow ? cmd.flow_label : fmt::format("{}", fmt::join(cmd.snapshots, ", "));
  if (cmd.network_out) *cmd.network_out = r.network;
  write_atomically((dir / "network.h5").string(), [&](const std::string& p) { write_network_h5(p, r, mesh, f, o.partition.method, sources, c.text(), c.effective_text(), o.reconcile); });
  write_atomically((dir / "compartments.vtu").string(), [&](const std::string& p) { write_compartments_vtu(p, mesh, r, one_d); });
  std::string csv = "id,name,cells,volume_m3,alpha_s,beta0_m2.5_s,theta_m2_s2,beta0_spread_decades,residence_time_s,Da,beta0_rate_m2.5_s\n";
  for (int k = 0; k < r.network.size(); ++k) {
    const auto& e = r.report[static_cast<std::size_t>(k)];
    csv += fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.9g},{:.6g},{:.9g}\n", k, r.network.name[static_cast<std::size_t>(k)], e.cells,
                       e.volume, e.alpha, e.beta0, e.theta, e.beta0_spread, e.residence_time, e.damkohler,
                       r.network.beta0_rate.empty() ? std::nan("") : r.network.beta0_rate[static_cast<std::size_t>(k)]);
  }
  write_text_atomically(dir / "compartments.csv", csv);
  // the distribution of beta0 over the solids volume (thesis Figure 9.2, right): 40 bins in log10
  {
    double lo = 1e300, hi = -1e300, total = 0.0;
    for (std::size_t i = 0; i < f.volume.size(); ++i) {
      const double lb = cp::log_beta0(f.beta0[i]);
      lo = std::min(lo, lb);
      hi = std::max(hi, lb);
      total += f.alpha[i] * f.volume[i];
    }
    if (!(hi > lo)) hi = lo + 1e-6;
    const int bins = 40;
    std::vector<double> w(bins, 0.0);
    for (std::size_t i = 0; i < f.volume.size(); ++i) {
      const int b = std::min(bins - 1, static_cast<int>((cp::log_beta0(f.beta0[i]) - lo) / (hi - lo) * bins));
      w[static_cast<std::size_t>(b)] += f.alpha[i] * f.volume[i];
    }
    std::string t = "beta0_low_m2.5_s,beta0_high_m2.5_s,solids_volume_fraction\n";
    for (int b = 0; b < bins; ++b)
      t += fmt::format("{:.6g},{:.6g},{:.6g}\n", std::pow(10.0, lo + (hi - lo) * b / bins), std::pow(10.0, lo + (hi - lo) * (b + 1) / bins),
                       total > 0 ? w[static_cast<std::size_t>(b)] / total : 0.0);
    write_text_atomically(dir / "beta0_distribution.csv", t);
  }
  // plots: the beta0 distribution always; the compartment map for 2D meshes (all cell
  // centres in one z plane)
  bool planar = !one_d;
  for (const auto& cc : mesh.cell_centre) planar = planar && std::abs(cc[2] - mesh.cell_centre.front()[2]) < 1e-12;
  std::vector<std::string> pngs{(dir / "beta0_distribution.png").string()};
  if (planar) pngs.push_back((dir / "compartments.png").string());
  if (opt.plots) run_plot("plot_compartments.py", {(dir / "network.h5").string()}, pngs, opt.quiet);
  if (!opt.quiet) {
    std::printf("hsgsim: %zu cells -> %d compartments (%s) in %.0f ms; imbalance %.2e -> %.2e (largest flow change %.3g, %d flows set to 0)\n",
                mesh.cells(), r.network.size(), o.partition.method.c_str(), ms, r.imbalance_before, r.imbalance_after, r.max_change,
                r.clamped_flows);
    for (const auto& n : r.notes) std::printf("hsgsim: note: %s\n", n.c_str());
    if (r.boundary_flux > 0) std::printf("hsgsim: note: %.3g m3/s of solids flux crosses the mesh boundary and is not in the network\n", r.boundary_flux);
    std::printf("hsgsim: outputs in %s (network.h5, compartments.vtu, compartments.csv, beta0_distribution.csv/png)\n", opt.out_dir.c_str());
  }
  return 0;
}

}  // namespace hsgsim::pipeline
