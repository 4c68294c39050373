#pragma once
//! \file pipeline/io/snapshot_vtk.hpp
//! Flow snapshots written by other CFD codes, read with VTK's readers into a FlowField:
//! XML .vtu (unstructured) and .vtr (rectilinear), multiblock .vtm (OpenFOAM's foamToVTK:
//! the block named "internal", else the first unstructured grid), legacy .vtk. The cell
//! graph (shared faces) is built from the mesh: faces are matched by their sorted point
//! ids; areas and normals by Newell's formula; cell volumes by the divergence theorem over
//! the faces (2D meshes: in one x-y plane, 1 m deep). Point data are moved to cells when a field has no cell
//! data. Field names are mapped (target -> source); unmapped targets try the usual names:
//!   alpha_s <- alpha_s, alpha.particles, alpha.solids;  U_s <- U_s, U.particles, U.solids;
//!   Theta <- Theta, Theta.particles;  beta0 <- beta0.

#include <map>
#include <string>
#include <vector>

#include "cfd/field.hpp"

namespace hsgsim::pipeline {

//! Any input, however malformed, gives either a FlowField or an InputError (pipeline/case/
//! case.hpp) naming the file (file:line in an ASCII legacy file), the block or array, and the
//! cell, face or point: an unreadable, empty or truncated file; a count that does not match
//! the others or the file's size; a point id outside the points; a cell of an unsupported
//! type or with the wrong number of points; a field with the wrong number of values or
//! components, a NaN or inf value, alpha_s outside [0, 1]. Nothing is printed.
[[nodiscard]] cfd::FlowField read_vtk_snapshot(const std::string& path, const std::map<std::string, std::string>& rename,
                                               std::vector<std::string>* notes = nullptr);

}  // namespace hsgsim::pipeline
