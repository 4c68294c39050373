#include "pipeline/io/checkpoint_h5.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "pipeline/io/h5.hpp"

namespace hsgsim::pipeline {

namespace {
using Vec = std::vector<double>;
// Every array of the state and of the averages, each with its dataset name: one table for
// the writer and the reader.
struct FlowArray {
  const char* name;
  Vec cfd::TwoFluidState::*field;
};
constexpr FlowArray kFlow[] = {
    {"alpha", &cfd::TwoFluidState::alpha},       {"theta", &cfd::TwoFluidState::theta},     {"ws", &cfd::TwoFluidState::ws},
    {"wg", &cfd::TwoFluidState::wg},             {"p", &cfd::TwoFluidState::p},             {"shear", &cfd::TwoFluidState::shear},
    {"us", &cfd::TwoFluidState::us},             {"ug", &cfd::TwoFluidState::ug},           {"vs", &cfd::TwoFluidState::vs},
    {"vg", &cfd::TwoFluidState::vg},             {"flux_s", &cfd::TwoFluidState::flux_s},   {"flux_g", &cfd::TwoFluidState::flux_g},
    {"prev_alpha", &cfd::TwoFluidState::prev_alpha}, {"prev_ws", &cfd::TwoFluidState::prev_ws}, {"prev_wg", &cfd::TwoFluidState::prev_wg},
    {"prev_us", &cfd::TwoFluidState::prev_us},   {"prev_ug", &cfd::TwoFluidState::prev_ug}, {"prev_vs", &cfd::TwoFluidState::prev_vs},
    {"prev_vg", &cfd::TwoFluidState::prev_vg}};
struct AverageArray {
  const char* name;
  Vec cfd::FieldAverages::*field;
};
constexpr AverageArray kAvg[] = {{"avg_alpha", &cfd::FieldAverages::alpha}, {"avg_theta", &cfd::FieldAverages::theta},
                                 {"avg_ws", &cfd::FieldAverages::ws},       {"avg_p", &cfd::FieldAverages::p},
                                 {"avg_shear", &cfd::FieldAverages::shear}, {"avg_us", &cfd::FieldAverages::us},
                                 {"avg_vs", &cfd::FieldAverages::vs},       {"avg_flux_s", &cfd::FieldAverages::flux_s}};
// The numeric history columns: a member, or (member null) the torque of side `side`; an
// optional column may be missing (a checkpoint of an earlier version): zeros.
struct HistoryColumn {
  const char* name;
  double cfd::HistoryRow::*field;
  int side;
  bool optional = false;
};
constexpr HistoryColumn kHist[] = {
    {"time", &cfd::HistoryRow::time, 0},           {"dt", &cfd::HistoryRow::dt, 0},
    {"torque_west", nullptr, 0},                   {"torque_east", nullptr, 1},
    {"torque_south", nullptr, 2},                  {"torque_north", nullptr, 3},
    {"mean_theta", &cfd::HistoryRow::mean_theta, 0}, {"kinetic_energy", &cfd::HistoryRow::kinetic_energy, 0},
    {"max_alpha", &cfd::HistoryRow::max_alpha, 0}, {"solids_volume", &cfd::HistoryRow::solids_volume, 0},
    {"bed_height", &cfd::HistoryRow::bed_height, 0}, {"wall_height", &cfd::HistoryRow::wall_height, 0},
    {"slip", &cfd::HistoryRow::slip, 0},           {"linear_iterations", &cfd::HistoryRow::linear_iterations, 0, true},
    {"direct_solves", &cfd::HistoryRow::direct_solves, 0, true}};
double get(const cfd::HistoryRow& r, const HistoryColumn& c) { return c.field ? r.*c.field : r.torque[static_cast<std::size_t>(c.side)]; }
void set(cfd::HistoryRow& r, const HistoryColumn& c, double v) {
  if (c.field) r.*c.field = v;
  else r.torque[static_cast<std::size_t>(c.side)] = v;
}
std::string read_attribute(const H5::H5Object& o, const std::string& name) {
  const H5::Attribute a = o.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}
}  // namespace

void write_checkpoint_h5(const std::string& path, const cfd::TransientProgress& p, const std::string& case_text, const std::string& scene,
                         int nx, int ny) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  h5::write_text(root, "case", case_text);
  h5::attribute(root, "scene", scene);
  h5::attribute(root, "grid", fmt::format("{} x {}", nx, ny));
  H5::Group flow = file.createGroup("/flow");
  const cfd::TwoFluidState& s = p.flow;
  h5::write(flow, "scalars", {s.time, static_cast<double>(s.step), s.dt, s.slip}, {4});
  for (const auto& a : kFlow) h5::write(flow, a.name, s.*a.field, {(s.*a.field).size()});
  H5::Group prog = file.createGroup("/progress");
  h5::write(prog, "scalars", {p.next_sample, p.steady_time, p.alpha_bed, p.averages.duration, p.linear_iterations, p.direct_solves}, {6});
  for (const auto& a : kAvg) h5::write(prog, a.name, p.averages.*a.field, {(p.averages.*a.field).size()});
  H5::Group hg = file.createGroup("/history");
  const std::size_t n = p.history.size();
  std::vector<double> col(n);
  for (const auto& c : kHist) {
    for (std::size_t r = 0; r < n; ++r) col[r] = get(p.history[r], c);
    h5::write(hg, c.name, col, {n});
  }
  for (std::size_t r = 0; r < n; ++r) col[r] = p.history[r].packing_cells;
  h5::write(hg, "packing_cells", col, {n});
  std::vector<std::string> lim(n);
  for (std::size_t r = 0; r < n; ++r) lim[r] = p.history[r].limit;
  h5::write_strings(hg, "limit", lim);
}

Checkpoint read_checkpoint_h5(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(fmt::format("{}: no such checkpoint", path));
  Checkpoint c;
  std::string where = "the file";
  try {
    H5::Exception::dontPrint();
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    where = "attributes";
    c.case_text = h5::read_text(root, "case");
    c.scene = read_attribute(root, "scene");
    if (std::sscanf(read_attribute(root, "grid").c_str(), "%d x %d", &c.nx, &c.ny) != 2) throw std::runtime_error("grid attribute");
    H5::Group flow = file.openGroup("/flow");
    cfd::TwoFluidState& s = c.progress.flow;
    where = "/flow/scalars";
    const auto sc = h5::read(flow, "scalars");
    if (sc.size() != 4) throw std::runtime_error("/flow/scalars has " + std::to_string(sc.size()) + " values, not 4");
    s.time = sc[0];
    s.step = static_cast<long>(sc[1]);
    s.dt = sc[2];
    s.slip = sc[3];
    for (const auto& a : kFlow) {
      where = std::string("/flow/") + a.name;
      s.*a.field = h5::read(flow, a.name);
    }
    H5::Group prog = file.openGroup("/progress");
    where = "/progress/scalars";
    const auto ps = h5::read(prog, "scalars");
    // 6 values; 4 in a checkpoint of an earlier version (no linear-solve counts: from 0)
    if (ps.size() != 6 && ps.size() != 4)
      throw std::runtime_error("/progress/scalars has " + std::to_string(ps.size()) + " values, not 6");
    c.progress.next_sample = ps[0];
    c.progress.steady_time = ps[1];
    c.progress.alpha_bed = ps[2];
    c.progress.averages.duration = ps[3];
    c.progress.linear_iterations = ps.size() == 6 ? ps[4] : 0.0;
    c.progress.direct_solves = ps.size() == 6 ? ps[5] : 0.0;
    for (const auto& a : kAvg) {
      where = std::string("/progress/") + a.name;
      c.progress.averages.*a.field = h5::read(prog, a.name);
    }
    H5::Group hg = file.openGroup("/history");
    auto column = [&](const char* name) {
      where = std::string("/history/") + name;
      return h5::read(hg, name);
    };
    const Vec packing = column("packing_cells");
    auto& rows = c.progress.history;
    rows.resize(packing.size());
    for (std::size_t r = 0; r < rows.size(); ++r) rows[r].packing_cells = static_cast<int>(packing[r]);
    for (const auto& col : kHist) {
      if (col.optional && H5Lexists(hg.getId(), col.name, H5P_DEFAULT) <= 0) continue;  // zeros
      const Vec v = column(col.name);
      if (v.size() != rows.size()) throw std::runtime_error(where + ": column length differs");
      for (std::size_t r = 0; r < rows.size(); ++r) set(rows[r], col, v[r]);
    }
    where = "/history/limit";
    const auto lim = h5::read_strings(hg, "limit");
    if (lim.size() != c.progress.history.size()) throw std::runtime_error(where + ": column length differs");
    for (std::size_t r = 0; r < lim.size(); ++r) c.progress.history[r].limit = lim[r];
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot read {} ({}): not an hsgsim checkpoint, or truncated", path, where, e.getDetailMsg()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
  return c;
}

}  // namespace hsgsim::pipeline
