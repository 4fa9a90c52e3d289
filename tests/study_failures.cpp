// Where the methods fail (issue 4, item 7), measured by `capsule study` and asserted:
//   stability: eq. (2.17) over Ca = 0.01-0.1, axisym levels 2-4 and 3D levels 1-2;
//   film:      the thin-film limit of the near-singular wall integration;
//   folds:     the wavelength of the 3D hoop-tension oscillation halves from level 2 to
//              level 3, at about twice the node spacing (the paper, section 3.1).
// ctest label `study` (the folds study runs the reference case at level 3: about 25 min
// on 2 cores).

#include "study_support.hpp"

using namespace capsule::testing;

TEST(FailureStudy, StabilityLimitFollowsEq217) {
  const Table t = run_study("stability", "", "capsule-study-stability");
  expect_eq_2_17(t);
  for (const double ca : {0.01, 0.03, 0.1}) {
    const double axisym = dt_max(t, 2, 3, ca) / dt_max(t, 2, 4, ca);
    const double threed = dt_max(t, 3, 1, ca) / dt_max(t, 3, 2, ca);
    EXPECT_GT(axisym, 1.4) << ca;
    EXPECT_LT(axisym, 2.9) << ca;
    EXPECT_GT(threed, 1.4) << ca;  // 3D dh halves from level 1 to 2
    EXPECT_LT(threed, 2.9) << ca;
  }
}

TEST(FailureStudy, ThinFilmLimit) {
  const Table t = run_study("film", "", "capsule-study-film");
  // The film narrows as the capsule grows; the reference size ratio a/R = 1.1 is inside
  // the converged range of both models (the comparison of section 3 relies on it).
  double last = 1.0;
  for (std::size_t i = 0; i < t.at("size_ratio").size(); ++i)
    if (t.at("dimension")[i] == 2 && t.at("mesh_level")[i] == 4) {
      EXPECT_LT(t.at("film")[i], last) << t.at("size_ratio")[i];
      last = t.at("film")[i];
    }
  const std::string limits =
      slurp(std::filesystem::temp_directory_path() / "capsule-study-film" / "film.json");
  const auto number = [&limits](const std::string& key) {
    const auto p = limits.find("\"" + key + "\":");
    return p == std::string::npos ? NAN : std::strtod(limits.c_str() + p + key.size() + 3, nullptr);
  };
  EXPECT_GE(number("axisym"), 1.1);
  EXPECT_GE(number("3d"), 1.1);
}

TEST(FailureStudy, FoldWavelengthFollowsTheMesh) {
  const Table t = run_study("folds", "", "capsule-study-folds");
  ASSERT_EQ(t.at("mesh_level").size(), 2u);
  const double l2 = t.at("wavelength")[0], l3 = t.at("wavelength")[1];
  EXPECT_GT(l2 / l3, 1.4);
  EXPECT_LT(l2 / l3, 2.8);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(t.at("wavelength_over_dh")[i], 1.0);
    EXPECT_LT(t.at("wavelength_over_dh")[i], 4.0);
  }
}
