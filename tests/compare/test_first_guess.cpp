// The first guesses of the 3D steady solve (compare/first_guess.hpp): a shape of one capsule
// mesh level interpolated onto the next, and a finished run's steady shape.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <tuple>

#include "common/run/io.hpp"
#include "compare/pairing/first_guess.hpp"
#include "threed/mesh.hpp"

using namespace capsule;

namespace {

// An affine deformation of the sphere of radius a at the nodes of level `level`.
std::vector<double> stretched(int level, double a, const Eigen::Matrix3d& m) {
  const threed::SurfaceMesh s = threed::icosphere(level, a);
  std::vector<double> x(3 * s.nodes());
  for (int i = 0; i < s.nodes(); ++i) {
    Eigen::Map<Eigen::Vector3d> xi(&x[3 * i]);
    xi = m * s.x.row(i).transpose();
  }
  return x;
}

}  // namespace

TEST(RefineShape, KeepsTheSharedNodesAndFollowsASmoothDeformation) {
  const double a = 1.1;
  Eigen::Matrix3d m;
  m << 1.2, 0.1, 0.0, 0.0, 0.9, 0.0, 0.05, 0.0, 1.3;
  std::vector<double> worsts;
  for (int coarse : {1, 2}) {
    const threed::SurfaceMesh c = threed::icosphere(coarse, a),
                              f = threed::icosphere(coarse + 1, a);
    const std::vector<double> xf =
        compare::refine_shape(coarse, coarse + 1, a, stretched(coarse, a, m));
    ASSERT_EQ(xf.size(), 3u * f.nodes());
    int shared = 0;
    double worst = 0;
    for (int i = 0; i < f.nodes(); ++i) {
      const Eigen::Vector3d got = Eigen::Map<const Eigen::Vector3d>(&xf[3 * i]);
      const Eigen::Vector3d want = m * f.x.row(i).transpose();
      // A coarse P2 node (corner or projected edge midpoint) is a node of the finer mesh too:
      // its position is carried over exactly.
      for (int j = 0; j < c.nodes(); ++j)
        if ((c.x.row(j) - f.x.row(i)).norm() < 1e-12) {
          ++shared;
          EXPECT_LT((got - want).norm(), 1e-12) << "level " << coarse << " node " << i;
        }
      worst = std::max(worst, (got - want).norm());
    }
    EXPECT_EQ(shared, c.nodes());
    worsts.push_back(worst);
    RecordProperty("worst_level_" + std::to_string(coarse), std::to_string(worst));
  }
  // The others: within the P2 geometry error of the coarse sphere, third order in h (eight
  // times less per level, asymptotically).
  EXPECT_GT(worsts[0] / worsts[1], 5.0);
  EXPECT_LT(worsts[1], 1.5e-3 * a);
}

// A finished run's folder as the first guess (`capsule run --first-guess`): its final shape
// at the same level is taken as it is, one level coarser refined; a run of another a/ell or
// pore, not steady, or missing is refused with the reason.
TEST(FolderFirstGuess, TakesTheSteadyShapeOfAMatchingRunAndRefusesOthers) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("capsule_fg_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const double a = 0.9;
  Eigen::Matrix3d m;
  m << 1.1, 0.0, 0.0, 0.0, 0.95, 0.0, 0.0, 0.0, 0.97;
  auto write = [&](int level, const std::string& outcome, double ratio) {
    const std::vector<double> x = stretched(level, a, m);
    common::write_h5(dir / "result.h5",
                     {{"model", std::string("3d")},
                      {"pore", std::string("circle")},
                      {"outcome", outcome},
                      {"size_ratio", ratio},
                      {"ca", 0.04},
                      {"mesh_level", static_cast<long>(level)}},
                     {{"shape/nodes", {x.size() / 3, 3}, x}});
    return x;
  };
  common::Scene s;
  s.model = common::ModelKind::ThreeD, s.pore = common::PoreKind::Circle;
  s.size_ratio = a, s.mesh = 2, s.steady_solve = true;
  std::string why;
  const std::vector<double> same = write(2, "steady", a);
  compare::FirstGuess g = compare::folder_first_guess(s, dir, why);
  EXPECT_EQ(g.state, same);
  EXPECT_NE(g.name.find("(Ca 0.04, level 2)"), std::string::npos) << g.name;

  write(1, "steady", a);
  g = compare::folder_first_guess(s, dir, why);
  ASSERT_EQ(g.state.size(), 3u * threed::icosphere(2, a).nodes());
  EXPECT_EQ(g.state, compare::refine_shape(1, 2, a, stretched(1, a, m)));

  for (const auto& [level, outcome, ratio, reason] :
       {std::tuple{2, "continuous_elongation", a, "continuous_elongation"},
        std::tuple{2, "steady", 1.0, "a/ell 1,"}, std::tuple{3, "steady", a, "level 3"}}) {
    write(level, outcome, ratio);
    why.clear();
    EXPECT_TRUE(compare::folder_first_guess(s, dir, why).state.empty()) << reason;
    EXPECT_NE(why.find(reason), std::string::npos) << why;
  }
  why.clear();
  EXPECT_TRUE(compare::folder_first_guess(s, dir / "nowhere", why).state.empty());
  EXPECT_NE(why.find("does not exist"), std::string::npos) << why;
  fs::remove_all(dir);
}
