// Case files: every rejection names the line and key; defaults, units and overrides.
#include <gtest/gtest.h>

#include "helpers.hpp"

#include "pipeline/case/case.hpp"
#include "pipeline/run/pbm_case.hpp"
#include "pipeline/run/run_pbm.hpp"

using namespace hsgsim::pipeline;

namespace {
const char* kBase = R"([pbm.grid]
solid_mass = { min = "1e-12 kg", ratio = 2.0, sections = 20 }
[pbm.initial]
number = "1e12 1/m3"
solid_mass = "1e-10 kg"
[pbm.time]
end = "60 s"
[pbm.aggregation]
kernel = "constant"
rate = "1e-13 m3/s"
)";

std::string message(const std::string& text, const std::vector<std::string>& sets = {}) {
  return test::message_of([](const Case& c) { return pbm_setup_checked(c); }, text, "case.toml", sets);
}
using test::expect_has;
}  // namespace

TEST(Case, BaseCaseIsValidAndInSI) {
  const Case c = Case::from_string(kBase, "case.toml");
  const auto s = pbm_setup(c).spec;
  EXPECT_DOUBLE_EQ(s.t_end, 60.0);
  EXPECT_DOUBLE_EQ(s.solid.min, 1e-12);
  EXPECT_EQ(s.solid.sections, 20);
  EXPECT_EQ(s.outputs, 61);  // default
  EXPECT_DOUBLE_EQ(s.material.solid_density, 1500.0);
  EXPECT_DOUBLE_EQ(s.aggregation->scale[0], 1e-13);
}

TEST(Case, UnknownKeySuggestsTheNearest) {
  const std::string m2 = message(std::string(kBase) + "[pbm.solver]\nrtoll = 1e-6\n");
  expect_has(m2, "case.toml:12:9: pbm.solver.rtoll = 1e-06");
  expect_has(m2, "did you mean 'pbm.solver.rtol'");
}

TEST(Case, WrongType) {
  const std::string m = message(std::string(kBase) + "[pbm.solver]\nrtol = \"tight\"\n");
  expect_has(m, "case.toml:12:8: pbm.solver.rtol = \"tight\"");
  expect_has(m, "expected a number");
}

TEST(Case, OutOfRange) {
  const std::string m = message(std::string(kBase) + "[pbm.solver]\nrtol = 0.5\n");
  expect_has(m, "pbm.solver.rtol = 0.5");
  expect_has(m, "allowed: [1e-14, 0.01]");
}

TEST(Case, MissingRequiredKey) {
  std::string t = kBase;
  t.replace(t.find("end = \"60 s\"\n"), 13, "outputs = 5\n");
  expect_has(message(t), "pbm.time.end is missing");
}

TEST(Case, UnparsableUnit) {
  std::string t = kBase;
  t.replace(t.find("\"60 s\""), 6, "\"60 sec\"");
  const std::string m = message(t);
  expect_has(m, "case.toml:7:7: pbm.time.end = \"60 sec\"");
  expect_has(m, "unknown unit 'sec'");
}

TEST(Case, WrongDimension) {
  std::string t = kBase;
  t.replace(t.find("\"60 s\""), 6, "\"60 kg\"");
  const std::string m = message(t);
  expect_has(m, "pbm.time.end = \"60 kg\"");
  expect_has(m, "expected a time (s), got a mass (kg)");
}

TEST(Case, UnknownKernelListsTheChoices) {
  std::string t = kBase;
  t.replace(t.find("\"constant\""), 10, "\"tan\"");
  const std::string m = message(t);
  expect_has(m, "case.toml:9:10: pbm.aggregation.kernel = \"tan\"");
  expect_has(m, "allowed: constant, sum, product, eke");
}

TEST(Case, KernelRateMustHaveTheKernelsUnit) {
  std::string t = kBase;
  t.replace(t.find("\"1e-13 m3/s\""), 12, "\"1e-13 m3/(kg s)\"");
  expect_has(message(t), "expected a volumetric flow (m3/s)");
}

TEST(Case, SetOverridesAndIsValidated) {
  const Case c = Case::from_string(kBase, "case.toml", {"pbm.time.end=2 min", "pbm.solver.rtol=1e-8"});
  EXPECT_DOUBLE_EQ(pbm_setup(c).spec.t_end, 120.0);
  EXPECT_DOUBLE_EQ(pbm_setup(c).spec.rtol, 1e-8);
  expect_has(message(kBase, {"pbm.time.ned=5"}), "did you mean 'pbm.time.end'");
  expect_has(message(kBase, {"pbm.solver.rtol=5"}), "--set: pbm.solver.rtol = 5");
}

TEST(Case, UnknownCompartmentInFlows) {
  const std::string t = std::string(kBase) +
                        "[[pbm.compartments]]\nname = \"a\"\nvolume = \"1 L\"\n[pbm.exchange]\nflows = [[\"a\", \"b\", \"1e-5 m3/s\"]]\n";
  expect_has(message(t), "no compartment named 'b'; known: a");
}

TEST(Case, TomlSyntaxErrorHasALocation) {
  expect_has(message("[pbm.time\nend = 3\n"), "case.toml:1:");
}

TEST(Case, DefaultCaseIsValid) {
  const Case c = Case::from_string(default_case_text(), "default");
  const auto s = pbm_setup_checked(c).spec;
  EXPECT_EQ(s.network.size(), 3);
  EXPECT_TRUE(s.aggregation.has_value());
  EXPECT_EQ(s.nucleation.size(), 1u);
  EXPECT_EQ(s.growth.size(), 2u);
}

TEST(Case, EchoedValuesAreCut) {
  // an unknown key holding a 5 MB array: the message names the key and shows 80 characters
  std::string big = "huge = [";
  for (int i = 0; i < 500000; ++i) big += "1.2345678, ";
  big += "0]\n";
  const std::string m = message(std::string(kBase) + big);  // the last table of kBase is [pbm.aggregation]
  expect_has(m, "pbm.aggregation.huge = [1.2345678, 1.2345678,");
  expect_has(m, "characters)");
  EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
  // a --set with a long value is cut too
  const std::string m2 = message(kBase, {std::string("pbm.time.end=") + std::string(100000, 'x')});
  EXPECT_LT(m2.size(), 400u) << m2.substr(0, 400);
  expect_has(m2, "pbm.time.end");
}

TEST(Case, AnUnknownKeyOfMegabytesIsAnsweredQuickly) {
  // the nearest-key suggestion compares the key's beginning only
  const std::string key(2000000, 'k');
  const std::string m = message(std::string(kBase) + "[pbm.solver]\n" + key + " = 1\n");
  expect_has(m, "unknown key");
  EXPECT_LT(m.size(), 600u);
}
