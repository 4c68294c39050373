#pragma once
// The disc impeller most transient tests run: 1.3 mm glass beads (the Material defaults), the
// transported Theta, a friction shear floor of 1 1/s, a 15 mm bed in a 50 mm tall vessel on a
// 10 x 20 mesh, Johnson-Jackson plate and wall.
#include <numbers>

#include "cfd/models/closures.hpp"
#include "cfd/scenes/disc_impeller.hpp"

namespace hsgsim::cfd::test {
inline Closures disc_closures() {
  ModelChoice c;
  c.temperature = "transport";
  c.friction_params.shear_floor = 1.0;
  return Closures(Material{}, c);
}
inline DiscImpellerSpec coarse_disc(double rpm) {
  DiscImpellerSpec s;
  s.angular_speed = rpm * 2.0 * std::numbers::pi / 60.0;
  s.bed_height = 0.015;
  s.vessel_height = 0.05;
  s.cells_r = 10;
  s.cells_z = 20;
  s.plate.kind = WallKind::johnson_jackson;
  s.wall.kind = WallKind::johnson_jackson;
  return s;
}
}  // namespace hsgsim::cfd::test
