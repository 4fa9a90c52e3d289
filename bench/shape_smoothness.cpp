// How smooth the 3D pore velocity and the membrane load are along a path of small shape
// changes about a given state (the scale of a steady solve's Newton steps, 1e-4 to 1e-2 ell,
// not the difference quotients' 1e-7 of velocity_smoothness): where the steady residual
// jumps or kinks at that scale, Newton's local model fails there and the solve cycles.
//
// Usage: shape_smoothness NODES.txt SQUARE(0|1) A CA TF(0|1) LEVEL AMPLITUDE [SAMPLES]
// NODES.txt: the state's node positions, one node per line (x y z, in ell), e.g. from
// `h5dump -d /shape/nodes` of a run's result.h5. Along y(s) = y0 + s v, s in [0, 1], v a
// random direction with max |v| = AMPLITUDE: the second differences of the load q and of
// the velocity u over the samples; smooth fields give (ds)^2 f'' everywhere alike, a kink a
// spike of ds |f'| at one sample, a jump a spike of the jump itself. For the largest spike:
// the node, its gap to the wall, its wrinkled fraction at y0, and the median second
// difference over samples for comparison.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "common/physics/scene.hpp"
#include "threed/model.hpp"
#include "threed/run.hpp"

using namespace capsule;

namespace {

struct Spike {
  double largest = 0, median = 0;
  Eigen::Index node = 0;
  int sample = 0;
};

// The largest component of the second differences of f over the samples, and the median of
// the per-sample maxima.
Spike spikes(const std::vector<threed::Points>& f) {
  Spike s;
  std::vector<double> per_sample;
  for (std::size_t k = 1; k + 1 < f.size(); ++k) {
    const threed::Points d2 = f[k + 1] - 2.0 * f[k] + f[k - 1];
    Eigen::Index node = 0, c = 0;
    const double m = d2.cwiseAbs().maxCoeff(&node, &c);
    per_sample.push_back(m);
    if (m > s.largest) s.largest = m, s.node = node, s.sample = int(k);
  }
  std::sort(per_sample.begin(), per_sample.end());
  s.median = per_sample[per_sample.size() / 2];
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 8) {
    std::fprintf(stderr,
                 "usage: shape_smoothness NODES SQUARE A CA TF LEVEL AMPLITUDE [SAMPLES]\n");
    return 2;
  }
  common::Scene s;
  s.model = common::ModelKind::ThreeD;
  s.scene = common::SceneKind::Pore;
  s.pore = std::atoi(argv[2]) ? common::PoreKind::Square : common::PoreKind::Circle;
  s.size_ratio = std::atof(argv[3]);
  s.ca = std::atof(argv[4]);
  s.membrane =
      std::atoi(argv[5]) ? common::MembraneKind::TensionField : common::MembraneKind::Plain;
  s.mesh = std::atoi(argv[6]);
  const double amplitude = std::atof(argv[7]);
  const int samples = argc > 8 ? std::atoi(argv[8]) : 40;
  omp_set_num_threads(2);
  const threed::Model m(threed::model_options(s));
  const int n = m.mesh().nodes();
  threed::Points y0(n, 3);
  std::ifstream in(argv[1]);
  for (int i = 0; i < n; ++i) in >> y0(i, 0) >> y0(i, 1) >> y0(i, 2);
  if (!in) return std::fprintf(stderr, "%s: fewer than %d nodes\n", argv[1], n), 2;
  const std::vector<double> wrinkled = m.membrane().node_wrinkled(y0);
  auto gap = [&](Eigen::Index i) {
    const double r = s.pore == common::PoreKind::Square
                         ? std::max(std::abs(y0(i, 0)), std::abs(y0(i, 1)))
                         : std::hypot(y0(i, 0), y0(i, 1));
    return 1.0 - r;
  };
  std::srand(11);
  std::printf("level %d, %s pore, a %.2f, Ca %.3f, %s; amplitude %.1e, %d samples\n", s.mesh,
              s.pore == common::PoreKind::Square ? "square" : "circular", s.size_ratio, s.ca,
              argv[5][0] == '1' ? "tension-field" : "plain", amplitude, samples);
  std::printf("dir  field     largest   median    ratio  node  gap    wrinkled  sample\n");
  for (int d = 0; d < 3; ++d) {
    threed::Points v = threed::Points::Random(n, 3);
    v *= amplitude / v.cwiseAbs().maxCoeff();
    std::vector<threed::Points> q, u;
    for (int k = 0; k <= samples; ++k) {
      const threed::Points y = y0 + (double(k) / samples) * v;
      q.push_back(m.membrane().load(y));
      u.push_back(m.velocities(y));
    }
    const Spike sq = spikes(q), su = spikes(u);
    for (const auto& [name, sp] : {std::pair{"load", sq}, std::pair{"velocity", su}})
      std::printf("%3d  %-8s  %.2e  %.2e  %6.1f  %4ld  %.3f  %.2f      %d\n", d, name, sp.largest,
                  sp.median, sp.largest / sp.median, static_cast<long>(sp.node), gap(sp.node),
                  wrinkled.empty() ? 0.0 : wrinkled[sp.node], sp.sample);
  }
}
