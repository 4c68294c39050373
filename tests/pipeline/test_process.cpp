// The process's pieces: the population placed into a new network keeps every section's
// number, and each compartment gets its share of the solids; the wetting tables interpolate.
#include <cmath>
#include <numbers>
#include <numeric>

#include <gtest/gtest.h>

#include "pipeline/run/process.hpp"

using namespace hsgsim;
using namespace hsgsim::pipeline;

TEST(Process, RedistributeKeepsTheVesselsPopulationAndFollowsTheSolids) {
  const pbm::Layout from{6, 2};
  const std::vector<double> vol{1e-4, 3e-4};
  std::vector<double> y(from.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 1e6 * (1.0 + static_cast<double>(i % 7));
  compartments::Network to;
  to.name = {"a", "b", "c"};
  to.volume = {2e-4, 1e-4, 1e-4};
  to.alpha_s = {0.5, 0.1, 0.2};
  to.beta0 = to.theta = {1e-12, 1e-12, 1e-12};
  to.Q.assign(9, 0.0);
  const std::vector<double> out = redistribute(from, vol, y, to);
  const pbm::Layout L{6, 3};
  ASSERT_EQ(out.size(), L.size());
  const double solids = 0.5 * 2e-4 + 0.1 * 1e-4 + 0.2 * 1e-4;
  for (int c = 0; c < 6; ++c) {
    const double before = y[from.n(c, 0)] * vol[0] + y[from.n(c, 1)] * vol[1];
    double after = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double share = to.alpha_s[static_cast<std::size_t>(k)] * to.volume[static_cast<std::size_t>(k)] / solids;
      EXPECT_NEAR(out[L.n(c, k)] * to.volume[static_cast<std::size_t>(k)] / (share * before), 1.0, 1e-14);
      after += out[L.n(c, k)] * to.volume[static_cast<std::size_t>(k)];
    }
    EXPECT_NEAR(after / before, 1.0, 1e-14);
  }
  for (int q = 0; q < 3; ++q) {
    const double before = y[from.out(0, q)] * vol[0] + y[from.out(1, q)] * vol[1];
    double after = 0.0;
    for (int k = 0; k < 3; ++k) after += out[L.out(k, q)] * to.volume[static_cast<std::size_t>(k)];
    EXPECT_NEAR(after / before, 1.0, 1e-14);
  }
  // the granules' concentration follows alpha: N_k / alpha_k is one number
  EXPECT_NEAR((out[L.n(2, 0)] / 0.5) / (out[L.n(2, 1)] / 0.1), 1.0, 1e-14);
  to.alpha_s = {0.0, 0.0, 0.0};
  EXPECT_THROW((void)redistribute(from, vol, y, to), std::invalid_argument);
}

TEST(Process, WettingColumnIsLinearBetweenRowsAndConstantBeyond) {
  const WettingColumn e{{0.0, 0.1, 0.2}, {0.9, 0.7, 0.5}};
  EXPECT_DOUBLE_EQ(e.at(-1.0, 0.3), 0.9);
  EXPECT_DOUBLE_EQ(e.at(0.0, 0.3), 0.9);
  EXPECT_NEAR(e.at(0.05, 0.3), 0.8, 1e-15);
  EXPECT_NEAR(e.at(0.15, 0.3), 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(e.at(0.2, 0.3), 0.5);
  EXPECT_DOUBLE_EQ(e.at(5.0, 0.3), 0.5);
  const WettingColumn none;
  EXPECT_DOUBLE_EQ(none.at(0.1, 0.3), 0.3);
}

// Ennis et al. 1991 by hand: e_dry 0.9, 1 mm granules of 1400 kg/m3 at L/S 0.15 (h = 30.4 um over
// 1 um asperities), Theta 0.04 m2/s2 (u0 = 4 sqrt(Theta/pi) = 0.4514 m/s)
TEST(Process, StokesRestitutionIsEnnisAndItsFloorSmooth) {
  StokesWetting w;
  w.on = true;
  w.asperity = 1e-6;
  w.liquid_density = 1000.0;
  w.floor = 0.3;
  const double h = 0.15 / 1.15 * 1400.0 * 1e-3 / 6000.0, u0 = 4.0 * std::sqrt(0.04 / std::numbers::pi);
  const double crit = (1.0 + 1.0 / 0.9) * std::log(h / 1e-6);
  for (double mu : {1e-3, 1e-2}) {  // water: barely wetter than dry; 10 mPa s: a third lost
    w.viscosity = mu;
    const StokesRestitution r = stokes_restitution(w, 0.9, 1e-3, 1400.0, 0.15, 0.04);
    const double st = 4.0 * 1400.0 * 1e-3 * u0 / (9.0 * mu);
    EXPECT_NEAR(r.stokes / st, 1.0, 1e-12);
    EXPECT_NEAR(r.critical / crit, 1.0, 1e-12);
    EXPECT_NEAR(r.e_wet, 0.9 * (1.0 - crit / st), 1e-12);
    EXPECT_NEAR(r.e, r.e_wet, 1e-6);  // far above the floor: the floor does not act (w e^-12 at 10 mPa s)
  }
  w.viscosity = 5e-2;  // St 5.6 < St* 7.2: the pairs stick; the floor holds e at f
  const StokesRestitution stick = stokes_restitution(w, 0.9, 1e-3, 1400.0, 0.15, 0.04);
  EXPECT_LT(stick.e_wet, 0.0);
  EXPECT_NEAR(stick.e, 0.3, 1e-6);
  // smooth: at e_wet = f, e = f + (f/10) ln 2; continuous and increasing through it
  double last = 0.3;
  for (double mu = 6e-2; mu > 5e-3; mu *= 0.98) {  // St 4.7 .. 56: through the floor
    w.viscosity = mu;
    const StokesRestitution r = stokes_restitution(w, 0.9, 1e-3, 1400.0, 0.15, 0.04);
    EXPECT_GE(r.e, 0.3);
    EXPECT_GE(r.e, r.e_wet);
    EXPECT_GE(r.e, last);
    EXPECT_LT(r.e - last, 0.05);
    last = r.e;
  }
  // dry, or a layer thinner than the asperities, or no Theta yet: e_dry
  EXPECT_EQ(stokes_restitution(w, 0.9, 1e-3, 1400.0, 0.0, 0.04).e, 0.9);
  EXPECT_EQ(stokes_restitution(w, 0.9, 1e-3, 1400.0, 1e-4, 0.04).e, 0.9);  // h = 0.02 um
  EXPECT_EQ(stokes_restitution(w, 0.9, 1e-3, 1400.0, 0.15, 0.0).e, 0.9);
}

TEST(Process, StageKeysAreCheckedWithTheirPlace) {
  const std::string base = R"(
[material]
density = "1500 kg/m3"
[cfd]
scene = "disc_impeller"
[compartments]
method = "auto"
[pbm.grid]
solid_mass  = { min = "1e-11 kg", ratio = 2.0, sections = 10 }
liquid_mass = { min = "4e-12 kg", ratio = 2.0, sections = 10 }
[pbm.initial]
distribution = "lognormal"
solid_mass = "1e-10 kg"
[pbm.aggregation]
kernel = "eke"
)";
  auto setup = [&](const std::string& more) { return process_setup(Case::from_string(base + more, "t.toml")); };
  const ProcessSpec p = setup("[[process.stages]]\nname = \"dry\"\nduration = \"30 s\"\nmechanisms = []\n"
                              "[[process.stages]]\nname = \"wet\"\nduration = \"2 min\"\nspeed = \"1500 rpm\"\nliquid_rate = \"1 g/s\"\n");
  ASSERT_EQ(p.stages.size(), 2u);
  EXPECT_FALSE(p.stages[0].aggregation);
  EXPECT_TRUE(p.stages[1].aggregation);
  EXPECT_DOUBLE_EQ(p.stages[1].duration, 120.0);
  EXPECT_NEAR(p.stages[1].speed, 1500.0 * 2.0 * M_PI / 60.0, 1e-12);
  EXPECT_NEAR(p.stages[0].speed, 800.0 * 2.0 * M_PI / 60.0, 1e-12);  // the scene's default
  EXPECT_DOUBLE_EQ(p.stages[1].liquid_rate, 1e-3);
  auto message = [&](const std::string& more) {
    try {
      (void)setup(more);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("[process]\n").find("no [[process.stages]]"), std::string::npos);
  EXPECT_NE(message("[[process.stages]]\nduration = \"1 s\"\n").find("process.stages[0].name"), std::string::npos);
  EXPECT_NE(message("[[process.stages]]\nname = \"x\"\n").find("process.stages[0].duration"), std::string::npos);
  EXPECT_NE(message("[[process.stages]]\nname = \"x\"\nduration = \"1 s\"\nliquid_as = \"nuclei\"\nliquid_rate = \"1 g/s\"\n").find("nucleus_solid_mass"),
            std::string::npos);
  EXPECT_NE(message("[pbm.time]\nend = \"1 s\"\n[[process.stages]]\nname = \"x\"\nduration = \"1 s\"\n").find("pbm.time"), std::string::npos);
  EXPECT_NE(message("[process.wetting]\nrestitution = [0.9]\n[[process.stages]]\nname = \"x\"\nduration = \"1 s\"\n").find("liquid_solid_ratio"),
            std::string::npos);
}
