#include "pipeline/io/flow_output.hpp"

#include <cmath>
#include <numbers>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <fmt/format.h>

#include "pipeline/io/h5.hpp"

namespace hsgsim::pipeline {

void write_flow_h5(const std::string& path, const cfd::FlowField& f, const std::string& case_text, const std::string& status) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  h5::attribute(root, "scene", f.scene);
  h5::attribute(root, "time_s", fmt::format("{:.17g}", f.time));
  for (const auto& [k, v] : f.attributes) h5::attribute(root, k, v);
  h5::write_text(root, "case", case_text);
  h5::attribute(root, "status", status);
  const hsize_t n = f.cells(), nf = f.faces();
  H5::Group mesh = file.createGroup("/mesh");
  std::vector<double> c3;
  for (const auto& c : f.cell_centre) c3.insert(c3.end(), c.begin(), c.end());
  h5::write(mesh, "cell_centre", c3, {n, 3}, "m");
  h5::write(mesh, "cell_volume", f.cell_volume, {n}, "m3");
  H5::Group faces = file.createGroup("/faces");
  h5::write_ints(faces, "owner", f.owner);
  h5::write_ints(faces, "neighbour", f.neighbour);
  std::vector<double> fc;
  for (const auto& c : f.face_centre) fc.insert(fc.end(), c.begin(), c.end());
  h5::write(faces, "centre", fc, {nf, 3}, "m");
  h5::write(faces, "area", f.face_area, {nf}, "m2");
  std::vector<double> n3;
  for (const auto& v : f.face_normal) n3.insert(n3.end(), v.begin(), v.end());
  h5::write(faces, "normal", n3, {nf, 3});
  h5::write(faces, "phi_s", f.phi_s, {nf}, "m3/s");
  h5::write_strings(faces, "patch", f.boundary_patch);
  H5::Group fields = file.createGroup("/fields");
  auto unit = [&](const std::string& k) {
    const auto it = f.units.find(k);
    return it == f.units.end() ? std::string() : it->second;
  };
  for (const auto& [k, v] : f.scalars) h5::write(fields, k, v, {n}, unit(k));
  for (const auto& [k, v] : f.vectors) {
    std::vector<double> flat;
    for (const auto& e : v) flat.insert(flat.end(), e.begin(), e.end());
    h5::write(fields, k, flat, {n, 3}, unit(k));
  }
}

cfd::FlowField read_flow_h5(const std::string& path) {
  cfd::FlowField f;
  H5::Exception::dontPrint();
  std::string where = "/";
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    for (const char* name : {"scene", "geometry", "material", "models"}) {
      if (!root.attrExists(name)) continue;
      H5::Attribute a = root.openAttribute(name);
      std::string s;
      a.read(a.getStrType(), s);
      if (std::string(name) == "scene") f.scene = s;
      else f.attributes[name] = s;
    }
    std::vector<hsize_t> dims;
    auto rows3 = [&](const H5::Group& g, const std::string& name) {
      where = name;
      const auto v = h5::read(g, name, &dims);
      if (dims.size() != 2 || dims[1] != 3) throw std::runtime_error(fmt::format("{} must be N x 3", name));
      std::vector<std::array<double, 3>> out(dims[0]);
      for (std::size_t i = 0; i < dims[0]; ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
      return out;
    };
    auto ints = [&](const H5::Group& g, const std::string& name) {
      where = name;
      const H5::DataSet d = g.openDataSet(name);
      hsize_t n = 0;
      d.getSpace().getSimpleExtentDims(&n);
      std::vector<int> out(n);
      if (n) d.read(out.data(), H5::PredType::NATIVE_INT);
      return out;
    };
    H5::Group mesh = file.openGroup("/mesh");
    f.cell_centre = rows3(mesh, "cell_centre");
    where = "/mesh/cell_volume";
    f.cell_volume = h5::read(mesh, "cell_volume");
    H5::Group faces = file.openGroup("/faces");
    f.owner = ints(faces, "owner");
    f.neighbour = ints(faces, "neighbour");
    where = "/faces/area";
    f.face_area = h5::read(faces, "area");
    f.face_normal = rows3(faces, "normal");
    f.face_centre = faces.nameExists("centre") ? rows3(faces, "centre") : std::vector<std::array<double, 3>>(f.owner.size(), {0, 0, 0});
    if (faces.nameExists("phi_s")) {
      where = "/faces/phi_s";
      f.phi_s = h5::read(faces, "phi_s");
    }
    f.boundary_patch.assign(f.owner.size(), "");
    H5::Group fields = file.openGroup("/fields");
    for (hsize_t i = 0; i < fields.getNumObjs(); ++i) {
      const std::string name = fields.getObjnameByIdx(i);
      where = "/fields/" + name;
      const auto v = h5::read(fields, name, &dims);
      if (dims.size() == 1) f.scalars[name] = v;
      else if (dims.size() == 2 && dims[1] == 3) {
        auto& out = f.vectors[name];
        out.resize(dims[0]);
        for (std::size_t k = 0; k < dims[0]; ++k) out[k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
      }
    }
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot read {} ({}): not an hsgsim flow.h5, or truncated", path, where, e.getDetailMsg()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
  try {
    f.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
  return f;
}

namespace {
// The view's cells carry the fields of cell source[k], vectors rotated by angle[k] about z.
void write_cells_with_fields(const std::string& path, vtkUnstructuredGrid* grid, const cfd::FlowField& f,
                             const std::vector<std::size_t>& source, const std::vector<double>& angle) {
  for (const auto& [name, v] : f.scalars) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(static_cast<vtkIdType>(source.size()));
    for (std::size_t c = 0; c < source.size(); ++c) a->SetValue(static_cast<vtkIdType>(c), v[source[c]]);
    grid->GetCellData()->AddArray(a);
  }
  for (const auto& [name, v] : f.vectors) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(static_cast<vtkIdType>(source.size()));
    for (std::size_t c = 0; c < source.size(); ++c) {
      const auto& e = v[source[c]];
      const double cs = std::cos(angle[c]), sn = std::sin(angle[c]);
      // the field's (radial, tangential, axial) components in the rotated frame
      const double t[3] = {e[0] * cs - e[1] * sn, e[0] * sn + e[1] * cs, e[2]};
      a->SetTuple(static_cast<vtkIdType>(c), t);
    }
    grid->GetCellData()->AddArray(a);
  }
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetCompressorTypeToZLib();
  if (w->Write() != 1) throw std::runtime_error(fmt::format("VTK could not write {}", path));
}
}  // namespace

void write_flow_vtu(const std::string& path, const cfd::FlowField& f, bool annular) {
  vtkNew<vtkPoints> pts;
  vtkNew<vtkUnstructuredGrid> grid;
  const std::size_t n = f.cells();
  // cell k of the view -> cell of the field, and the angle for rotating vectors
  std::vector<std::size_t> source;
  std::vector<double> angle;
  const bool one_d = f.faces() == n + 1;
  if (one_d) {
    std::vector<double> xf(n + 1);
    for (std::size_t k = 0; k <= n; ++k) xf[k] = f.face_centre[k][0];
    const int sectors = annular ? 72 : 1;
    const double height = annular ? 0.0 : 0.1 * (xf[n] - xf[0]);
    for (int s = 0; s <= sectors; ++s) {
      const double th = annular ? 2.0 * std::numbers::pi * s / sectors : 0.0;
      for (std::size_t k = 0; k <= n; ++k) {
        if (annular) pts->InsertNextPoint(xf[k] * std::cos(th), xf[k] * std::sin(th), 0.0);
        else pts->InsertNextPoint(xf[k], s * height, 0.0);
      }
    }
    grid->SetPoints(pts);
    for (int s = 0; s < sectors; ++s)
      for (std::size_t k = 0; k < n; ++k) {
        const auto a = static_cast<vtkIdType>(s * (n + 1) + k), b = static_cast<vtkIdType>((s + 1) * (n + 1) + k);
        const vtkIdType q[4] = {a, a + 1, b + 1, b};
        grid->InsertNextCell(VTK_QUAD, 4, q);
        source.push_back(k);
        angle.push_back(annular ? 2.0 * std::numbers::pi * (s + 0.5) / sectors : 0.0);
      }
  } else {
    for (int z = 0; z < 2; ++z)
      for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) pts->InsertNextPoint(x, y, z);
    grid->SetPoints(pts);
    const vtkIdType h[8] = {0, 1, 3, 2, 4, 5, 7, 6};
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, h);
    source.push_back(0);
    angle.push_back(0.0);
  }
  write_cells_with_fields(path, grid, f, source, angle);
}

void write_grid2d_vtu(const std::string& path, const cfd::Grid2D& g, const cfd::FlowField& f) {
  if (f.cells() != static_cast<std::size_t>(g.cells()))
    throw std::invalid_argument(fmt::format("VTK view: {} cells in the field, {} in the grid", f.cells(), g.cells()));
  vtkNew<vtkPoints> pts;
  vtkNew<vtkUnstructuredGrid> grid;
  const auto& xe = g.x_edges();
  const auto& ye = g.y_edges();
  for (double y : ye)
    for (double x : xe) pts->InsertNextPoint(x, y, 0.0);
  grid->SetPoints(pts);
  const auto nxp = static_cast<vtkIdType>(xe.size());
  std::vector<std::size_t> source;
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const vtkIdType a = j * nxp + i, b = (j + 1) * nxp + i;
      const vtkIdType q[4] = {a, a + 1, b + 1, b};
      grid->InsertNextCell(VTK_QUAD, 4, q);
      source.push_back(static_cast<std::size_t>(g.cell(i, j)));
    }
  write_cells_with_fields(path, grid, f, source, std::vector<double>(source.size(), 0.0));
}

}  // namespace hsgsim::pipeline
