// Unit parsing: values in SI and dimensions.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "pipeline/case/units.hpp"

using namespace hsgsim::pipeline;

namespace {
void expect(const char* text, double si, Dimension d) {
  const Quantity q = parse_quantity(text);
  EXPECT_NEAR(q.value / si, 1.0, 1e-12) << text;
  EXPECT_TRUE(q.dim == d) << text << " -> " << q.dim.str();
}
}  // namespace

TEST(Units, TheIssueExamples) {
  expect("1.3 mm", 1.3e-3, Dimension{{0, 1, 0}});
  expect("800 rpm", 800 * 2 * std::numbers::pi / 60, Dimension{{0, 0, -1}});
  expect("38 deg", 38 * std::numbers::pi / 180, Dimension{});
  expect("2 min", 120, Dimension{{0, 0, 1}});
  expect("1e-5 m3/s", 1e-5, Dimension{{0, 3, -1}});
  expect("1e12 1/m3", 1e12, Dimension{{0, -3, 0}});
  expect("1e-4 m3/(kg s)", 1e-4, Dimension{{-1, 3, -1}});
  expect("3e-6 m2.5/s", 3e-6, Dimension{{0, 2.5, -1}});
  expect("0.01 m2/s2", 0.01, Dimension{{0, 2, -2}});
  expect("1500 kg/m3", 1500, Dimension{{1, -3, 0}});
  expect("5 g", 5e-3, Dimension{{1, 0, 0}});
  expect("2e8 1/(m3 s)", 2e8, Dimension{{0, -3, -1}});
  expect("3 um", 3e-6, Dimension{{0, 1, 0}});
  expect("50 mPa s", 0.05, Dimension{{1, -1, -1}});  // viscosities: mPa s and centipoise
  expect("50 cP", 0.05, Dimension{{1, -1, -1}});
  expect("1.8e-5 Pa s", 1.8e-5, Dimension{{1, -1, -1}});
}

TEST(Units, RejectsNonsense) {
  EXPECT_THROW((void)parse_quantity("mm 3"), std::invalid_argument);
  EXPECT_THROW((void)parse_quantity("3 furlongs"), std::invalid_argument);
  EXPECT_THROW((void)parse_quantity("3 m/(s"), std::invalid_argument);
  EXPECT_THROW((void)parse_quantity("inf m"), std::invalid_argument);
}

TEST(Units, SpellsDimensions) {
  EXPECT_EQ(parse_unit("m3/(kg s)").dim.str(), "m3/(kg s)");
  EXPECT_EQ(parse_unit("kg/m3").dim.str(), "kg/m3");
}

TEST(Units, MicrosecondsAsTheSchemaWritesThem) {
  expect("10 us", 1e-5, Dimension{{0, 0, 1}});
  expect("10 µs", 1e-5, Dimension{{0, 0, 1}});
}

TEST(Units, TheWholeStringIsRead) {
  // a power is digits with at most one decimal point; anything after it is an error
  for (const char* bad : {"1.3 mm1.0.9", "1.3 mm1.", "1 m^", "1 m2..5", "2 s-", "1 m1234567", "1 mm 5"})
    EXPECT_THROW((void)parse_quantity(bad), std::invalid_argument) << bad;
  expect("2 m^3", 2, Dimension{{0, 3, 0}});
  expect("1 s-1", 1, Dimension{{0, 0, -1}});
}

TEST(Units, AValueThatOverflowsInSIIsRejected) {
  EXPECT_THROW((void)parse_quantity("1e300 h3"), std::invalid_argument);  // 1e300 * 3600^3 s3 is not finite
  try {
    (void)parse_quantity("1e306 h");  // 3.6e309 s
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a finite quantity in SI"), std::string::npos) << e.what();
  }
}

TEST(Units, DeepParenthesesAreAnErrorNotAStackOverflow) {
  // found by fuzzing (tests/fuzz/regressions/units/): 200 000 nested '(' crashed hsgsim check
  const std::string ok = "1 " + std::string(32, '(') + "m" + std::string(32, ')');
  expect(ok.c_str(), 1, Dimension{{0, 1, 0}});
  const std::string deep = "1 " + std::string(200000, '(') + "m" + std::string(200000, ')');
  try {
    (void)parse_quantity(deep);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parentheses nested deeper than 32"), std::string::npos) << std::string(e.what()).substr(0, 200);
  }
}
