// Whole-contour inference (compare/inverse/contour.hpp, infer.hpp): the profile samples of a
// run, the distances of measured points to a model profile with the axial shift fitted, and
// infer over a synthetic database whose shapes are known in closed form: the contour must
// return the (a/ell, Ca) it was drawn at, cover the truth as often as its intervals claim, and
// pin G_s tighter than the length and apparent size alone.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "compare/cases/results.hpp"
#include "compare/inverse/contour.hpp"
#include "compare/inverse/infer.hpp"
#include "compare/inverse/laws.hpp"

namespace fs = std::filesystem;
using namespace capsule::compare;
using std::numbers::pi;

namespace {

// A spheroid-like profile of half-width b and half-length c whose sides are pushed forward by
// p (a bullet, then a parachute as p grows): y = b sin(theta), z = c cos(theta) + p sin^2.
std::vector<double> shape(double b, double c, double p) {
  std::vector<double> s(2 * kProfileSamples);
  for (int k = 0; k < kProfileSamples; ++k) {
    const double t = pi * k / (kProfileSamples - 1);
    s[k] = b * std::sin(t);
    s[kProfileSamples + k] = c * std::cos(t) + p * std::sin(t) * std::sin(t);
  }
  return s;
}

// The synthetic family: the capsule narrows and lengthens with Ca at fixed volume, and its
// rear hollows; L changes little with Ca at small a/ell, the shape much more. `law` 1 is a
// second law whose rear pole is also pushed in, by 6 Ca a (0.4 ell at Ca 0.08), which no
// (a/ell, Ca) of the first law mimics (alike as Ca goes to 0).
std::vector<double> family(double a, double ca, int law = 0) {
  const double b = std::min(a, 0.9) * (1.0 - 0.8 * ca);
  std::vector<double> s = shape(b, a * a * a / (b * b), 3.0 * ca * a);
  for (int k = 0; law && k < kProfileSamples; ++k)
    s[kProfileSamples + k] +=
        6.0 * ca * a * std::pow((1.0 - std::cos(pi * k / (kProfileSamples - 1))) / 2.0, 4);
  return s;
}

// Length and apparent size of samples: the axial extent and the widest half-width.
MetricVector metrics_of(const std::vector<double>& s, double a, double ca) {
  const auto z = s.begin() + kProfileSamples;
  const ProfileCurve c = profile_curve(s, 8);
  const double L =
      *std::max_element(c.z.begin(), c.z.end()) - *std::min_element(c.z.begin(), c.z.end());
  const double w = *std::max_element(c.y.begin(), c.y.end());
  return {L, w, *z - *(z + kProfileSamples - 1), 1.1 + 0.2 * a + 1.5 * ca};
}

// A database.csv of the family with its profile columns.
DatabaseModel database(int law = 0) {
  const fs::path p =
      fs::temp_directory_path() / ("contour_db" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(p);
    out << "size_ratio,ca,outcome,steady,length,axial_length,apparent_size_ratio,velocity";
    for (const char* yz : {"y", "z"})
      for (int k = 0; k < kProfileSamples; ++k) out << ",profile_" << yz << '_' << k;
    out << '\n';
    out.precision(17);
    for (int i = 0; i <= 10; ++i)
      for (double ca : {0.005, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1}) {
        const double a = 0.7 + 0.05 * i;
        const std::vector<double> s = family(a, ca, law);
        const MetricVector m = metrics_of(s, a, ca);
        out << a << ',' << ca << ",steady,1," << m[kLength] << ',' << m[kAxialLength] << ','
            << m[kApparentSize] << ',' << m[kVelocityRatio];
        for (double v : s) out << ',' << v;
        out << '\n';
      }
  }
  DatabaseModel db(p);
  fs::remove(p);
  return db;
}

struct Deviates {
  std::mt19937_64 g{20261222};
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u;
  double normal() { return n(g); }
  double uniform() { return u(g); }
};

// `points` contour points of family(a, ca, law) from a random place along the edge, each
// coordinate off by a pixel (0.02 ell), as infer's input.
InferInput noisy_contour(double a, double ca, int law, int points, Deviates& d) {
  Contour c = sample_contour(profile_curve(family(a, ca, law)), points, d.uniform());
  for (std::size_t j = 0; j < c.size(); ++j)
    c.y[j] += 0.02 * d.normal(), c.z[j] += 0.02 * d.normal();
  c.error = 0.02;
  InferInput in;
  in.contour = c;
  return in;
}

}  // namespace

TEST(Contour, SamplesOfASphereAreOnIt) {
  capsule::common::Profile p;
  for (int i = 0; i <= 200; ++i) {
    const double t = pi * i / 200;
    p.theta_over_pi.push_back(i / 200.0), p.y.push_back(0.8 * std::sin(t));
    p.z.push_back(0.8 * std::cos(t));
  }
  const std::vector<double> s = profile_samples(p);
  ASSERT_EQ(s.size(), 2u * kProfileSamples);
  for (int k = 0; k < kProfileSamples; ++k)
    EXPECT_NEAR(std::hypot(s[k], s[kProfileSamples + k]), 0.8, 1e-4) << k;  // chord of 1/200
  EXPECT_NEAR(s[kProfileSamples], 0.8, 1e-12);                              // front pole
  EXPECT_NEAR(s[2 * kProfileSamples - 1], -0.8, 1e-12);                     // rear pole
  p.theta_over_pi.back() = 0.9;  // a profile that stops short of the rear pole
  EXPECT_TRUE(profile_samples(p).empty());
}

TEST(Contour, DistancesRecoverTheShiftAndTheOffset) {
  const ProfileCurve c = profile_curve(shape(0.8, 0.8, 0.0));
  // The contour of a sphere of radius 0.83 about z = 0.37: every point 0.03 from the curve
  // once the shift is fitted.
  Contour m = sample_contour(profile_curve(shape(0.83, 0.83, 0.0)), 40, 0.37);
  m.error = 0.01;
  for (std::size_t j = 0; j < m.size(); j += 2) m.y[j] = -m.y[j];  // both halves of the image
  double z0 = 0;
  const std::vector<double> r = contour_residuals(c, m, {}, &z0);
  EXPECT_NEAR(z0, 0.37, 1e-6);
  for (double v : r) EXPECT_NEAR(v, 3.0, 1e-2);  // 1e-4 ell: the chords of the polylines
  // The model's own error adds in quadrature.
  EXPECT_NEAR(contour_residuals(c, m, {0.01})[5], 0.03 / std::hypot(0.01, 0.01), 1e-3);
}

TEST(Contour, InferReturnsTheShapeItWasDrawnFrom) {
  DatabaseModel db = database();
  ASSERT_TRUE(db.has_profiles());
  const double a = 0.93, ca = 0.047;
  InferInput in;
  in.contour = sample_contour(profile_curve(family(a, ca)), 60, -1.3);
  in.contour->error = 0.02;
  const InferResult r = infer(db, in);
  ASSERT_EQ(r.status, "ok") << r.message;
  // Points on the truth's own edge, in the cell that holds the family's kink (b stops growing
  // at a = 0.9): the interpolated profile is off there by its own error, which the likelihood
  // charges (its normalisation), so the answer may sit a fraction of that error aside, within
  // the intervals it claims.
  std::printf("a = %.5f [%.5f, %.5f] 95 %% [%.5f, %.5f]; Ca = %.5f [%.5f, %.5f]\n", r.a,
              r.a_interval[0], r.a_interval[1], r.a_interval[2], r.a_interval[3], r.ca,
              r.ca_interval[0], r.ca_interval[1]);
  EXPECT_NEAR(r.a, a, 3e-3);
  EXPECT_NEAR(r.ca, ca, 2e-3);
  EXPECT_LE(r.a_interval[2], a);
  EXPECT_GE(r.a_interval[3], a);
  EXPECT_LE(r.ca_interval[0], ca);
  EXPECT_GE(r.ca_interval[1], ca);
  EXPECT_NE(r.message.find("60 contour points"), std::string::npos) << r.message;
}

TEST(Contour, IntervalsCoverTheTruthAndAreNarrowerThanTheLengthsAlone) {
  // Truths from the prior, each measured twice: L and a_app with one pixel (0.02, 0.01), and
  // 40 contour points with one pixel each, both with the velocity to 1 %.
  DatabaseModel db = database();
  Deviates d;
  const int n = 60;
  int in1 = 0, in2 = 0, answered = 0;
  double width_contour = 0, width_lengths = 0;
  int widths = 0;
  for (int k = 0; k < n; ++k) {
    const double a = 0.72 + 0.46 * d.uniform();
    const double ca = 0.006 * std::pow(0.09 / 0.006, d.uniform());
    const std::vector<double> s = family(a, ca);
    const MetricVector m = metrics_of(s, a, ca);
    InferInput in;
    const double vo = m[kVelocityRatio] * 1e-3;
    in.velocity = {vo * (1 + 0.01 * d.normal()), 0.01 * vo};
    in.viscosity = {1.0, 0.0};
    InferInput lengths = in;
    lengths.metric[kLength] = {m[kLength] + 0.02 * d.normal(), 0.02};
    lengths.metric[kApparentSize] = {m[kApparentSize] + 0.01 * d.normal(), 0.01};
    Contour c = sample_contour(profile_curve(s), 40, 2.0 * d.uniform() - 1.0);
    for (std::size_t j = 0; j < c.size(); ++j)
      c.y[j] += 0.02 * d.normal(), c.z[j] += 0.02 * d.normal();
    c.error = 0.02;
    in.contour = c;
    const InferResult r = infer(db, in), rl = infer(db, lengths);
    if (r.status != "ok") continue;
    ++answered;
    const double gs = 1e-3 / ca;
    in1 += r.shear_modulus_interval[0] <= gs && gs <= r.shear_modulus_interval[1];
    in2 += r.shear_modulus_interval[2] <= gs && gs <= r.shear_modulus_interval[3];
    if (rl.status == "ok") {
      ++widths;
      width_contour += std::log(r.shear_modulus_interval[1] / r.shear_modulus_interval[0]);
      width_lengths += std::log(rl.shear_modulus_interval[1] / rl.shear_modulus_interval[0]);
    }
  }
  std::printf(
      "G_s inside 68 %%: %.3f, inside 95 %%: %.3f of %d; 68 %% width against L, a_app: %.3f\n",
      double(in1) / answered, double(in2) / answered, answered, width_contour / width_lengths);
  ASSERT_GE(answered, n * 9 / 10);
  // Binomial spread over 60 draws: 0.06 at 0.683, 0.027 at 0.954.
  EXPECT_GE(double(in1) / answered, 0.56);
  EXPECT_LE(double(in1) / answered, 0.82);
  EXPECT_GE(double(in2) / answered, 0.88);
  ASSERT_GE(widths, n / 2);
  EXPECT_LT(width_contour, 0.5 * width_lengths);
}

TEST(Contour, TheLawThatMadeTheShapeFitsBetterWhereTheLawsDiffer) {
  // Two databases of two laws; contours (20 points of a pixel) of capsules made by each: at
  // Ca >= 0.05 the rears differ by several pixels, and a law named with a strong evidence
  // ratio must be the one that made the shape; at Ca 0.006 they differ by a fraction of a
  // pixel and infer must say that the measurements do not tell the laws apart.
  DatabaseModel first = database(0), second = database(1);
  const std::vector<ForwardModel*> models = {&first, &second};
  const std::vector<std::string> laws = {"first", "second"};
  Deviates d;
  int right = 0, strong = 0, undecided = 0;
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    const int law = k % 2;
    const double a = 0.75 + 0.35 * d.uniform(), ca = 0.05 + 0.04 * d.uniform();
    InferInput in = noisy_contour(a, ca, law, 20, d);
    const LawComparison lc = compare_laws(models, laws, in);
    ASSERT_GE(lc.best, 0) << lc.verdict;

    strong += lc.distinguishable;
    right += lc.distinguishable && lc.best == law;
    Contour small = sample_contour(profile_curve(family(a, 0.006, law)), 20, d.uniform());
    small.error = 0.02;
    in.contour = small;
    undecided += !compare_laws(models, laws, in).distinguishable;
  }
  std::printf("Ca >= 0.05: %d of %d named the right law (%d named one); Ca 0.006: %d undecided\n",
              right, n, strong, undecided);
  // Measured: 6 of 8 named, all rightly (the other two below the strong threshold: infer says
  // undecided, not wrong); 8 of 8 undecided at Ca 0.006.
  EXPECT_EQ(right, strong);  // never the wrong one
  EXPECT_GE(right, n / 2);
  EXPECT_GE(undecided, n * 3 / 4);
}

namespace {

// The same model claiming a larger error of its own (a worse-known law): every prediction
// alike, the profile error widened by `extra` ell.
class Widened final : public ForwardModel {
 public:
  Widened(ForwardModel& m, double extra) : m_(m), extra_(extra) {}
  std::optional<MetricVector> at(double a, double ca) override { return m_.at(a, ca); }
  MetricVector model_error(double a, double ca) const override { return m_.model_error(a, ca); }
  std::optional<std::vector<double>> profile_at(double a, double ca) override {
    return m_.profile_at(a, ca);
  }
  std::vector<double> profile_error(double a, double ca) const override {
    std::vector<double> e = m_.profile_error(a, ca);
    for (double& v : e) v = std::hypot(v, extra_);
    return e;
  }
  bool has_profiles() const override { return true; }
  std::vector<std::array<double, 2>> grid_points() const override { return m_.grid_points(); }
  std::array<double, 4> domain() const override { return m_.domain(); }
  std::string name() const override { return "widened"; }
  std::vector<std::array<double, 2>> search_points() const override { return m_.search_points(); }
  int evaluations() const override { return m_.evaluations(); }
  bool answers_fast() const override { return true; }

 private:
  ForwardModel& m_;
  double extra_;
};

}  // namespace

TEST(Contour, AModelThatClaimsALargerErrorDoesNotWinTheEvidenceByIt) {
  // The evidence weighs the likelihood with its normalisation: a model whose own error widens
  // it pays for that width. Without the charge, the widened twin fits every contour with a
  // smaller chi^2 and is named with a strong evidence ratio (40 points: the normalisation is
  // worth 40 ln(1 + e^2 / s^2) = 28 at e = s).
  DatabaseModel first = database(0);
  Widened twin(first, 0.02);
  const std::vector<ForwardModel*> models = {&first, &twin};
  const std::vector<std::string> laws = {"first", "widened"};
  Deviates d;
  int twin_named = 0, first_named = 0;
  for (int k = 0; k < 6; ++k) {
    const double a = 0.75 + 0.35 * d.uniform(), ca = 0.02 + 0.06 * d.uniform();
    const LawComparison lc = compare_laws(models, laws, noisy_contour(a, ca, 0, 40, d));
    ASSERT_GE(lc.best, 0) << lc.verdict;
    twin_named += lc.distinguishable && lc.best == 1;
    first_named += lc.distinguishable && lc.best == 0;
  }
  EXPECT_EQ(twin_named, 0);
  EXPECT_GE(first_named, 5);
}
