#include "pipeline/io/checkpoint_h5.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "pipeline/case/case.hpp"
#include "pipeline/io/h5.hpp"

namespace hsgsim::pipeline {

namespace {
using Vec = std::vector<double>;
// How long an array is on the grid, and the values it may hold.
enum class Len { cells, x_faces, y_faces, faces };
enum class Range { finite, alpha, positive };
// Every array of the state and of the averages, each with its dataset name: one table for
// the writer and the reader. The last step's fields (prev_*: BDF2's history and the
// solves' extrapolated first guesses) are all there or all empty.
struct FlowArray {
  const char* name;
  Vec cfd::TwoFluidState::*field;
  Len len;
  Range range = Range::finite;
  bool previous = false;  // one of the prev_* fields
};
constexpr FlowArray kFlow[] = {
    {"alpha", &cfd::TwoFluidState::alpha, Len::cells, Range::alpha},
    {"theta", &cfd::TwoFluidState::theta, Len::cells, Range::positive},
    {"ws", &cfd::TwoFluidState::ws, Len::cells},
    {"wg", &cfd::TwoFluidState::wg, Len::cells},
    {"p", &cfd::TwoFluidState::p, Len::cells},
    {"shear", &cfd::TwoFluidState::shear, Len::cells},
    {"us", &cfd::TwoFluidState::us, Len::x_faces},
    {"ug", &cfd::TwoFluidState::ug, Len::x_faces},
    {"vs", &cfd::TwoFluidState::vs, Len::y_faces},
    {"vg", &cfd::TwoFluidState::vg, Len::y_faces},
    {"flux_s", &cfd::TwoFluidState::flux_s, Len::faces},
    {"flux_g", &cfd::TwoFluidState::flux_g, Len::faces},
    {"prev_alpha", &cfd::TwoFluidState::prev_alpha, Len::cells, Range::alpha, true},
    {"prev_ws", &cfd::TwoFluidState::prev_ws, Len::cells, Range::finite, true},
    {"prev_wg", &cfd::TwoFluidState::prev_wg, Len::cells, Range::finite, true},
    {"prev_us", &cfd::TwoFluidState::prev_us, Len::x_faces, Range::finite, true},
    {"prev_ug", &cfd::TwoFluidState::prev_ug, Len::x_faces, Range::finite, true},
    {"prev_vs", &cfd::TwoFluidState::prev_vs, Len::y_faces, Range::finite, true},
    {"prev_vg", &cfd::TwoFluidState::prev_vg, Len::y_faces, Range::finite, true}};
// The time integrals of the averaging window: all empty before it begins, all there after.
struct AverageArray {
  const char* name;
  Vec cfd::FieldAverages::*field;
  Len len;
};
constexpr AverageArray kAvg[] = {{"avg_alpha", &cfd::FieldAverages::alpha, Len::cells}, {"avg_theta", &cfd::FieldAverages::theta, Len::cells},
                                 {"avg_ws", &cfd::FieldAverages::ws, Len::cells},       {"avg_p", &cfd::FieldAverages::p, Len::cells},
                                 {"avg_shear", &cfd::FieldAverages::shear, Len::cells}, {"avg_us", &cfd::FieldAverages::us, Len::x_faces},
                                 {"avg_vs", &cfd::FieldAverages::vs, Len::y_faces},     {"avg_flux_s", &cfd::FieldAverages::flux_s, Len::faces}};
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

constexpr int kMaxCells1D = 100000;            // cells along one axis (the schema's largest mesh)
constexpr std::size_t kMaxHistoryRows = 10000000;  // rows of /history

// Reads one checkpoint, knowing what is being read for the messages.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}
  std::string where = "the file";

  [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: {}: {}", path_, where, what)); }

  void set_grid(int nx, int ny) {
    nx_ = nx;
    ny_ = ny;
  }
  [[nodiscard]] std::size_t length(Len l) const {
    const auto nx = static_cast<std::size_t>(nx_), ny = static_cast<std::size_t>(ny_);
    switch (l) {
      case Len::cells: return nx * ny;
      case Len::x_faces: return (nx + 1) * ny;
      case Len::y_faces: return nx * (ny + 1);
      case Len::faces: break;
    }
    return (nx + 1) * ny + nx * (ny + 1);
  }
  [[nodiscard]] static const char* what(Len l) {
    switch (l) {
      case Len::cells: return "one per cell";
      case Len::x_faces: return "one per x-face, (nx + 1) ny";
      case Len::y_faces: return "one per y-face, nx (ny + 1)";
      case Len::faces: break;
    }
    return "one per face, (nx + 1) ny + nx (ny + 1)";
  }

  //! The 1D dataset of numbers `name` in group `g` (whose path is `gpath`) and its length,
  //! checked before anything is allocated.
  H5::DataSet numbers(const H5::Group& g, const std::string& gpath, const char* name, hsize_t& n) {
    where = gpath + "/" + name;
    if (H5Lexists(g.getId(), name, H5P_DEFAULT) <= 0) fail("missing");
    H5::DataSet d = g.openDataSet(name);
    if (d.getTypeClass() != H5T_FLOAT) fail("not an array of numbers");
    const H5::DataSpace s = d.getSpace();
    if (s.getSimpleExtentNdims() != 1) fail(fmt::format("has {} dimensions; allowed: 1", s.getSimpleExtentNdims()));
    s.getSimpleExtentDims(&n);
    return d;
  }
  static Vec load(const H5::DataSet& d, hsize_t n) {
    Vec v(static_cast<std::size_t>(n));
    if (n) d.read(v.data(), H5::PredType::NATIVE_DOUBLE);
    return v;
  }
  //! An array of the grid: `want` values (or none when `may_be_empty`).
  Vec array(const H5::Group& g, const std::string& gpath, const char* name, std::size_t want, bool may_be_empty, const char* what_len) {
    hsize_t n = 0;
    const H5::DataSet d = numbers(g, gpath, name, n);
    if (n != want && !(may_be_empty && n == 0))
      fail(fmt::format("has {} values; the grid {} x {} needs {} ({}){}", n, nx_, ny_, want, what_len, may_be_empty ? " or none" : ""));
    return load(d, n);
  }
  //! A list of n values where n is one of `allowed` (the message lists what they are).
  Vec list(const H5::Group& g, const std::string& gpath, const char* name, std::initializer_list<hsize_t> allowed, const char* what) {
    hsize_t n = 0;
    const H5::DataSet d = numbers(g, gpath, name, n);
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end()) fail(fmt::format("has {} values; allowed: {}", n, what));
    return load(d, n);
  }
  //! A history column: any length up to kMaxHistoryRows (the columns are compared after).
  Vec column(const H5::Group& g, const char* name) {
    hsize_t n = 0;
    const H5::DataSet d = numbers(g, "/history", name, n);
    if (n > kMaxHistoryRows) fail(fmt::format("has {} rows; allowed: at most {}", n, kMaxHistoryRows));
    return load(d, n);
  }
  //! Every value finite (and in its range); the message names the index and the value.
  void values(const Vec& v, Range r, const char* index_name = "cell") const {
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double x = v[k];
      if (!std::isfinite(x)) fail(fmt::format("{} {} is {}; allowed: finite", index_name, k, x));
      if (r == Range::alpha && !(x >= 0.0 && x < 1.0)) fail(fmt::format("alpha_s = {} in {} {}; allowed: 0 <= alpha_s < 1", x, index_name, k));
      if (r == Range::positive && !(x > 0.0)) fail(fmt::format("Theta = {} m2/s2 in {} {}; allowed: > 0", x, index_name, k));
    }
  }
  //! A scalar in [lo, hi] (finite); `name` as the message shows it.
  void scalar(double v, const char* name, double lo, double hi, const char* allowed) const {
    if (!std::isfinite(v) || v < lo || v > hi) fail(fmt::format("{} = {}; allowed: {}", name, v, allowed));
  }

 private:
  const std::string& path_;
  int nx_ = 0, ny_ = 0;
};

// One string attribute. H5Cpp's Attribute::read(type, std::string) trusts the file: a
// variable-length string holding NULL (an attribute created and never written) crashed it in
// strlen, and several variable-length strings would be written past its one pointer (found by
// fuzzing: tests/fuzz/regressions/checkpoint/).
std::string read_attribute(const Reader& rd, const H5::H5Object& o, const std::string& name) {
  const H5::Attribute a = o.openAttribute(name);
  if (a.getTypeClass() != H5T_STRING) rd.fail("not a string attribute");
  if (a.getSpace().getSimpleExtentNpoints() != 1) rd.fail("not a single string");
  const H5::StrType t = a.getStrType();
  std::string v;
  if (t.isVariableStr()) {
    char* p = nullptr;
    a.read(t, static_cast<void*>(&p));
    if (!p) rd.fail("a string that was never written");
    v = p;
    H5free_memory(p);
  } else {
    a.read(t, v);
  }
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

// "nx x ny" with nothing after it
bool parse_grid(const std::string& s, int& nx, int& ny) {
  int used = 0;
  return std::sscanf(s.c_str(), "%d x %d%n", &nx, &ny, &used) == 2 && static_cast<std::size_t>(used) == s.size();
}

// A dt_limit name as the solver writes it (cfl, acoustic, ...; empty for the first row): it goes
// into history.csv unquoted.
bool limit_name(const std::string& s) {
  if (s.size() > 32) return false;
  for (char ch : s)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) return false;
  return true;
}
}  // namespace

void write_checkpoint_h5(const std::string& path, const cfd::TransientProgress& p, const std::string& case_text,
                         const std::string& case_effective, const std::string& scene, int nx, int ny) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  h5::write_text(root, "case", case_text);
  h5::write_text(root, "case_effective", case_effective);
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
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: no such checkpoint", path));
  if (std::filesystem::is_directory(path, ec)) throw InputError(fmt::format("{}: a directory, not a checkpoint file", path));
  Checkpoint c;
  Reader rd(path);
  try {
    H5::Exception::dontPrint();
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    rd.where = "/case";
    c.case_text = h5::read_text(root, "case");
    rd.where = "/case_effective";
    if (root.nameExists("case_effective")) c.case_effective = h5::read_text(root, "case_effective");  // earlier formats: none
    rd.where = "attribute scene";
    c.scene = read_attribute(rd, root, "scene");
    rd.where = "attribute grid";
    const std::string grid = read_attribute(rd, root, "grid");
    if (!parse_grid(grid, c.nx, c.ny) || c.nx < 1 || c.ny < 1 || c.nx > kMaxCells1D || c.ny > kMaxCells1D)
      rd.fail(fmt::format("\"{}\"; allowed: \"nx x ny\" with 1 <= nx, ny <= {}", grid.substr(0, 40), kMaxCells1D));
    rd.set_grid(c.nx, c.ny);

    rd.where = "/flow";
    H5::Group flow = file.openGroup("/flow");
    cfd::TwoFluidState& s = c.progress.flow;
    const Vec sc = rd.list(flow, "/flow", "scalars", {4}, "4 (time, step, dt, slip)");
    rd.scalar(sc[0], "time", 0.0, std::numeric_limits<double>::max(), "finite, >= 0 s");
    rd.scalar(sc[1], "step", 0.0, 1e15, "a whole number, 0 .. 1e15");
    if (sc[1] != std::floor(sc[1])) rd.fail(fmt::format("step = {}; allowed: a whole number, 0 .. 1e15", sc[1]));
    rd.scalar(sc[2], "dt", 0.0, std::numeric_limits<double>::max(), "finite, >= 0 s");
    if (!(std::isfinite(sc[3]) && sc[3] >= 0.0 && sc[3] < 1.0)) rd.fail(fmt::format("slip = {}; allowed: 0 <= slip < 1", sc[3]));
    s.time = sc[0];
    s.step = static_cast<long>(sc[1]);
    s.dt = sc[2];
    s.slip = sc[3];
    bool prev_any = false, prev_all = true;
    for (const auto& a : kFlow) {
      Vec& v = s.*a.field;
      v = rd.array(flow, "/flow", a.name, rd.length(a.len), a.previous, Reader::what(a.len));
      rd.values(v, a.range);
      if (a.previous) {
        prev_any = prev_any || !v.empty();
        prev_all = prev_all && !v.empty();
      }
    }
    if (prev_any && !prev_all) {
      rd.where = "/flow/prev_*";
      rd.fail("the last step's fields are there only in part; allowed: every prev_ array, or none");
    }

    rd.where = "/progress";
    H5::Group prog = file.openGroup("/progress");
    // 6 values; 4 in a checkpoint of an earlier version (no linear-solve counts: from 0)
    const Vec ps = rd.list(prog, "/progress", "scalars", {6, 4},
                           "6 (next_sample, steady_time, alpha_bed, average duration, linear iterations, direct solves), or 4 (earlier format)");
    const double big = std::numeric_limits<double>::max();
    rd.scalar(ps[0], "next_sample", 0.0, big, "finite, >= 0 s");
    if (!std::isfinite(ps[1]) || ps[1] > s.time * (1.0 + 1e-12))
      rd.fail(fmt::format("steady_time = {}; allowed: < 0 (not yet steady) or <= the state's time {} s", ps[1], s.time));
    if (!(std::isfinite(ps[2]) && ps[2] > 0.0 && ps[2] < 1.0)) rd.fail(fmt::format("alpha_bed = {}; allowed: 0 < alpha_bed < 1", ps[2]));
    rd.scalar(ps[3], "average duration", 0.0, s.time * (1.0 + 1e-12), "0 .. the state's time");
    if (ps.size() == 6) {
      rd.scalar(ps[4], "linear iterations", 0.0, big, "finite, >= 0");
      rd.scalar(ps[5], "direct solves", 0.0, big, "finite, >= 0");
    }
    c.progress.next_sample = ps[0];
    c.progress.steady_time = ps[1];
    c.progress.alpha_bed = ps[2];
    c.progress.averages.duration = ps[3];
    c.progress.linear_iterations = ps.size() == 6 ? ps[4] : 0.0;
    c.progress.direct_solves = ps.size() == 6 ? ps[5] : 0.0;
    bool avg_any = false, avg_all = true;
    for (const auto& a : kAvg) {
      Vec& v = c.progress.averages.*a.field;
      v = rd.array(prog, "/progress", a.name, rd.length(a.len), true, Reader::what(a.len));
      rd.values(v, Range::finite);
      avg_any = avg_any || !v.empty();
      avg_all = avg_all && !v.empty();
    }
    rd.where = "/progress/avg_*";
    if (avg_any && !avg_all) rd.fail("the time averages are there only in part; allowed: every avg_ array, or none");
    if ((c.progress.averages.duration > 0.0) != avg_all)
      rd.fail(fmt::format("the average duration is {} s but the avg_ arrays are {}", c.progress.averages.duration, avg_all ? "there" : "empty"));

    rd.where = "/history";
    H5::Group hg = file.openGroup("/history");
    const Vec packing = rd.column(hg, "packing_cells");
    auto& rows = c.progress.history;
    rows.resize(packing.size());
    const double ncell = static_cast<double>(rd.length(Len::cells));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (!(packing[r] >= 0.0 && packing[r] <= ncell && packing[r] == std::floor(packing[r])))
        rd.fail(fmt::format("row {} is {}; allowed: a whole number of cells, 0 .. {}", r, packing[r], ncell));
      rows[r].packing_cells = static_cast<int>(packing[r]);
    }
    for (const auto& col : kHist) {
      if (col.optional && H5Lexists(hg.getId(), col.name, H5P_DEFAULT) <= 0) continue;  // zeros
      const Vec v = rd.column(hg, col.name);
      if (v.size() != rows.size()) rd.fail(fmt::format("has {} rows, /history/packing_cells {}", v.size(), rows.size()));
      rd.values(v, Range::finite, "row");
      for (std::size_t r = 0; r < rows.size(); ++r) set(rows[r], col, v[r]);
    }
    rd.where = "/history/time";
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].time < 0.0 || rows[r].time > s.time * (1.0 + 1e-12))
        rd.fail(fmt::format("row {} is {} s; allowed: 0 .. the state's time {} s", r, rows[r].time, s.time));
      if (r > 0 && rows[r].time < rows[r - 1].time) rd.fail(fmt::format("row {} ({} s) is before row {} ({} s); allowed: ascending", r, rows[r].time, r - 1, rows[r - 1].time));
    }
    rd.where = "/history/limit";
    if (H5Lexists(hg.getId(), "limit", H5P_DEFAULT) <= 0) rd.fail("missing");
    {
      const H5::DataSet d = hg.openDataSet("limit");
      if (d.getTypeClass() != H5T_STRING || !d.getStrType().isVariableStr()) rd.fail("not a list of strings");
      const H5::DataSpace sp = d.getSpace();
      hsize_t n = 0;
      if (sp.getSimpleExtentNdims() != 1) rd.fail(fmt::format("has {} dimensions; allowed: 1", sp.getSimpleExtentNdims()));
      sp.getSimpleExtentDims(&n);
      if (n != rows.size()) rd.fail(fmt::format("has {} rows, /history/packing_cells {}", n, rows.size()));
    }
    const auto lim = h5::read_strings(hg, "limit");
    for (std::size_t r = 0; r < lim.size(); ++r) {
      if (!limit_name(lim[r])) rd.fail(fmt::format("row {} is \"{}\"; allowed: a limit name (letters, digits, _)", r, lim[r].substr(0, 40)));
      rows[r].limit = lim[r];
    }
  } catch (const H5::Exception& e) {
    throw InputError(fmt::format("{}: {}: cannot read it ({}): not an hsgsim checkpoint, or truncated", path, rd.where, e.getDetailMsg()));
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // the h5 helpers name the dataset ("case: a string that was never written"); this names the file
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  return c;
}

void check_checkpoint_packing(const Checkpoint& k, const std::string& path, double alpha_max) {
  for (const auto* name : {"alpha", "prev_alpha"}) {
    const Vec& a = std::string(name) == "alpha" ? k.progress.flow.alpha : k.progress.flow.prev_alpha;
    for (std::size_t c = 0; c < a.size(); ++c)
      if (!(a[c] < alpha_max))
        throw InputError(fmt::format("{}: /flow/{}: alpha_s = {} in cell {}; allowed: below the case's packing limit alpha_max = {}", path, name, a[c], c,
                                     alpha_max));
  }
}

}  // namespace hsgsim::pipeline
