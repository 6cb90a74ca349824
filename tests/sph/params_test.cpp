// Bad input gets a ParamError naming the key: zero or negative spacing, h, density (hence
// mass), dt; fluid outside the container; wrong vector sizes; unknown keys; and the shipped
// scene files parse and validate.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/param_reader.h"
#include "sph/drivers/scene_params.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {
namespace {

WcsphParams read(const Json& j) {  // j outlives the reader
  ParamReader r(j, "/params");
  WcsphParams p = read_scene_and_overrides(r);
  r.finish();
  return p;
}

void expect_error(const Json& j, const std::string& key, const std::string& words) {
  try {
    read(j);
    FAIL() << "no error for " << j.dump();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/params/" + key) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(SphParams, DefaultsAreTheSeedBlock) {
  const WcsphParams p = read(Json::object());
  Wcsph<2> s(p, 0);
  EXPECT_EQ(s.fluid().size(), 6400u);  // 80 × 80
  EXPECT_DOUBLE_EQ(s.fluid().mass, 1000.0 * 0.02 * 0.02);
}

TEST(SphParams, RejectsBadValues) {
  expect_error({{"spacing", 0.0}}, "spacing", "positive particle spacing");
  expect_error({{"spacing", -0.01}}, "spacing", "positive particle spacing");
  expect_error({{"h", 0.0}}, "h", "positive support radius");
  expect_error({{"h", 0.01}}, "h", "at least the particle spacing");
  expect_error({{"rho0", -1.0}}, "rho0", "positive rest density");
  expect_error({{"dt", 0.0}}, "dt", "positive time step");
  expect_error({{"stiffness", -5.0}}, "stiffness", "positive stiffness");
  expect_error({{"gravity", {0.0, -9.8, 0.0}}}, "gravity", "dim components");
  expect_error({{"blocks", {{{"lo", {-3.0, -0.5}}, {"hi", {0.0, 0.5}}}}}}, "blocks", "inside the container");
  expect_error({{"dam_a", 1.0}, {"tank_length", 4.0}, {"tank_height", 3.0}}, "tank_length", "at least 6 dam_a");
  expect_error({{"walls", "sticky"}}, "walls", "expected one of");
  expect_error({{"reorder_every", -1}}, "reorder_every", "non-negative number of steps");
  expect_error({{"reorder_order", "hilbert"}}, "reorder_order", "expected one of");
  EXPECT_THROW(read({{"stifness", 70.0}}), ParamError);  // typo
}

TEST(SphParams, ShippedScenesValidate) {
  const std::filesystem::path dir = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/sph";
  int count = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".json") continue;
    const Json j{{"scene", f.path().string()}};
    ParamReader r(j, "/params");
    EXPECT_NO_THROW(read_scene_and_overrides(r)) << f.path();
    ++count;
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace lumiflow::sph
