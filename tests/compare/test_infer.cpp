// capsule infer's inversion (compare/infer.hpp) on databases of known smooth metrics: it must
// return the (a/ell, Ca) the measurements were made at, inside its interval, say when they
// lie outside the database or do not determine Ca, and give G_s = mu v_O / ((v_O/V) Ca).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "compare/inverse/infer.hpp"
#include "compare/inverse/posterior.hpp"
#include "compare/sweep/database.hpp"

namespace fs = std::filesystem;
using namespace capsule::compare;

namespace {

using Metrics = std::function<MetricVector(double a, double ca)>;

// A database.csv of capsule sweep's columns over a/ell 0.7 ... 1.2, Ca 0.005 ... 0.1.
fs::path write_database(const std::string& name, const Metrics& f,
                        const std::function<bool(double, double)>& steady = {}) {
  const fs::path p = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv");
  std::ofstream out(p);
  out << "size_ratio,ca,outcome,steady,length,axial_length,apparent_size_ratio,velocity\n";
  for (int i = 0; i <= 10; ++i)
    for (double ca : {0.005, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1}) {
      const double a = 0.7 + 0.05 * i;
      if (steady && !steady(a, ca)) continue;
      const MetricVector m = f(a, ca);
      out << a << ',' << ca << ",steady,1," << m[kLength] << ',' << m[kAxialLength] << ','
          << m[kApparentSize] << ',' << m[kVelocityRatio] << '\n';
    }
  out << "1.2,0.2,continuous_elongation,0,9,9,1,1\n";  // not steady: must be left out
  return p;
}

// The model of such a database; the file is removed once read.
DatabaseModel database(const std::string& name, const Metrics& f,
                       const std::function<bool(double, double)>& steady = {}) {
  const fs::path p = write_database(name, f, steady);
  DatabaseModel db(p);
  fs::remove(p);
  return db;
}

// Smooth, and like the charts: L grows with a and Ca, a_app a little below a.
MetricVector charted(double a, double ca) {
  const double L = 2.0 * a * (1.0 + 4.0 * ca * a) - 0.3;
  return {L, a * (0.99 - 0.2 * ca), L - 2.0 * ca, 1.1 + 0.2 * a + 1.5 * ca};
}

InferInput measured(const MetricVector& m, double length_error, double size_error) {
  InferInput in;
  in.metric[kLength] = {m[kLength], length_error};
  in.metric[kApparentSize] = {m[kApparentSize], size_error};
  return in;
}

}  // namespace

TEST(Infer, ReturnsTheCaseOffTheGridInsideItsInterval) {
  DatabaseModel db = database("infer_db", charted);
  EXPECT_EQ(db.rows(), 99u);  // the unsteady row left out
  for (const auto& [a, ca] :
       {std::pair{0.93, 0.037}, std::pair{1.08, 0.015}, std::pair{0.76, 0.072}}) {
    InferInput in = measured(charted(a, ca), 0.01, 0.005);
    in.velocity = {6.6e-3, 0.0};
    in.viscosity = {1.0, 0.0};
    const InferResult r = infer(db, in);
    ASSERT_EQ(r.status, "ok") << r.message;
    EXPECT_NEAR(r.a, a, 2e-3);
    EXPECT_NEAR(r.ca, ca, 0.02 * ca);
    EXPECT_LT(std::abs(r.a - a), r.a_error) << a << ' ' << ca;
    EXPECT_LT(std::abs(r.ca - ca), r.ca_error) << a << ' ' << ca;
    // G_s = mu v_O / ((v_O / V) Ca), eq. (4.4), with the model's v_O / V at the answer.
    EXPECT_NEAR(r.velocity_ratio, charted(r.a, r.ca)[kVelocityRatio], 1e-3);
    EXPECT_NEAR(r.shear_modulus, 6.6e-3 / (r.velocity_ratio * r.ca), 1e-9);
    EXPECT_GT(r.shear_modulus_error, 0.0);
  }
}

TEST(Infer, IntervalGrowsWithTheMeasurementErrors) {
  DatabaseModel db = database("infer_db_err", charted);
  const MetricVector m = charted(0.95, 0.04);
  const InferResult tight = infer(db, measured(m, 0.005, 0.002));
  const InferResult loose = infer(db, measured(m, 0.02, 0.008));
  ASSERT_EQ(tight.status, "ok");
  ASSERT_EQ(loose.status, "ok");
  // Linear propagation: four times the errors, four times the interval (the interpolation
  // error of these smooth metrics is negligible).
  EXPECT_NEAR(loose.ca_error / tight.ca_error, 4.0, 0.2);
  EXPECT_NEAR(loose.a_error / tight.a_error, 4.0, 0.2);
}

TEST(Infer, SaysWhenTheMeasurementsAreOutsideTheDatabase) {
  DatabaseModel db = database("infer_db_out", charted);
  // Longer than any capsule in the database at its size.
  MetricVector m = charted(0.9, 0.05);
  m[kLength] += 1.5;
  const InferResult r = infer(db, measured(m, 0.01, 0.005));
  EXPECT_EQ(r.status, "outside_database") << r.message;
  EXPECT_NE(r.message.find("outside"), std::string::npos);
}

TEST(Infer, SaysWhenTheShapeDoesNotDetermineCa) {
  // L independent of Ca (as at small Ca, where the capsule barely deforms): a_app fixes
  // a/ell, nothing fixes Ca.
  DatabaseModel db = database("infer_db_flat", [](double a, double ca) {
    return MetricVector{2.0 * a, a, 2.0 * a, 1.1 + ca};
  });
  const InferResult r = infer(db, measured({1.8, 0.9, 0, 0}, 0.01, 0.005));
  EXPECT_EQ(r.status, "ill_posed") << r.message;
  // With the velocity ratio measured too, Ca is determined again.
  InferInput in = measured({1.8, 0.9, 0, 0}, 0.01, 0.005);
  in.metric[kVelocityRatio] = {1.14, 0.002};
  const InferResult v = infer(db, in);
  ASSERT_EQ(v.status, "ok") << v.message;
  EXPECT_NEAR(v.ca, 0.04, 0.005);
}

TEST(Infer, InterpolationErrorOfAKinkedMetricIsNotZero) {
  // A metric with a kink between grid points (a parachute appearing) gives a leave-one-out
  // error; a linear one gives none (PCHIP reproduces it).
  DatabaseModel smooth = database("infer_db_lin", [](double a, double ca) {
    return MetricVector{1 + a + ca, a, 1 + a, 1.1};
  });
  EXPECT_LT(smooth.interpolation_error()[kLength], 1e-12);
  DatabaseModel kinked = database("infer_db_kink", [](double a, double ca) {
    return MetricVector{1 + a + 5 * std::max(0.0, ca - 0.035), a, 1 + a, 1.1};
  });
  EXPECT_GT(kinked.interpolation_error()[kLength], 1e-3);
}

TEST(GridTable, SmoothErrorIsContinuousWhereTheCellErrorSteps) {
  // A kink in Ca at 0.035 gives leave-one-out errors on the grid points about it. The cell
  // error (error_near) steps where (a, Ca) crosses a grid line; error_smooth, a blend of the
  // same corner values, must not, and must stay within the cell error.
  Database db;
  for (int i = 0; i <= 6; ++i) {
    DatabaseSeries s;
    s.a = 0.7 + 0.05 * i;
    for (double ca : {0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08}) {
      s.ca.push_back(ca);
      s.value["m"].push_back(s.a + 5 * std::max(0.0, ca - 0.035) * (1 + s.a));
    }
    db.series.push_back(s);
  }
  const GridTable t(db, {"m"});
  double step_near = 0, step_smooth = 0, largest = 0;
  for (double a : {0.72, 0.75, 0.81}) {
    double near_before = t.error_near(a, 0.015)[0], smooth_before = t.error_smooth(a, 0.015)[0];
    for (double ca = 0.015; ca < 0.07; ca += 1e-5) {
      const double near = t.error_near(a, ca)[0], smooth = t.error_smooth(a, ca)[0];
      EXPECT_LE(smooth, near + 1e-15) << a << ' ' << ca;
      step_near = std::max(step_near, std::abs(near - near_before));
      step_smooth = std::max(step_smooth, std::abs(smooth - smooth_before));
      largest = std::max(largest, smooth);
      near_before = near, smooth_before = smooth;
    }
  }
  EXPECT_GT(largest, 1e-3);                // the kink is seen
  EXPECT_GT(step_near, 0.1 * largest);     // the cell error steps
  EXPECT_LT(step_smooth, 1e-2 * largest);  // the smooth one: a 1e-5 step of Ca moves it 1e-3
}

TEST(Infer, AnswerOnTheLastSteadyCaOfItsRows) {
  // Rows from a/ell = 1.0 on end at Ca 0.06 (no steady shape above Ca_max): an answer there
  // has no point beyond it, and the derivatives must be taken on the other side.
  DatabaseModel db = database("infer_db_edge", charted,
                              [](double a, double ca) { return a < 0.99 || ca <= 0.06; });
  const InferResult r = infer(db, measured(charted(1.05, 0.06), 0.01, 0.005));
  ASSERT_EQ(r.status, "ok") << r.message;
  EXPECT_NEAR(r.a, 1.05, 2e-3);
  EXPECT_NEAR(r.ca, 0.06, 0.02 * 0.06);
}

TEST(Posterior, IntervalsOfAGaussianAreItsSigmas) {
  // chi^2 of a Gaussian in (a, ln Ca), correlated: the marginal intervals are the means +- one
  // and two standard deviations; ln G_s = -ln Ca + const with its own spread s adds in
  // quadrature.
  const double a0 = 0.9, c0 = std::log(0.03), sa = 0.01, sc = 0.15, rho = 0.6, s = 0.1;
  const PosteriorPoint f = [&](double a, double c) -> std::optional<std::array<double, 3>> {
    const double x = (a - a0) / sa, y = (c - c0) / sc;
    return std::array<double, 3>{(x * x - 2 * rho * x * y + y * y) / (1 - rho * rho), -c, 0.0};
  };
  const GridPosterior g = grid_posterior(f, {0.7, 1.15, std::log(0.005), std::log(0.15)}, s);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.a.lo1, a0 - sa, 0.02 * sa);
  EXPECT_NEAR(g.a.hi2, a0 + 2 * sa, 0.03 * sa);
  EXPECT_NEAR(g.ln_ca.hi1 - g.ln_ca.lo1, 2 * sc, 0.02 * sc);
  EXPECT_NEAR(g.ln_gs.hi1 - g.ln_gs.lo1, 2 * std::hypot(sc, s), 0.03 * sc);
  EXPECT_NEAR(0.5 * (g.ln_gs.lo2 + g.ln_gs.hi2), -c0, 0.01 * sc);
}

namespace {

// Deterministic deviates for the coverage test (the standard distributions differ by library).
struct Deviates {
  std::mt19937 g{20261221};
  double uniform() { return (double(g()) + 0.5) / 4294967296.0; }
  double normal() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2 * M_PI * uniform()); }
};

// Like the charts where Ca is hard to read: L grows with sqrt(Ca), so at small Ca it barely
// changes (the likelihood in ln Ca is long and skewed there), and a_app falls with Ca.
MetricVector curved(double a, double ca) {
  const double L = 2.0 * a + 1.2 * a * std::sqrt(ca);
  return {L, a * (1.0 - 0.6 * ca), L - 0.5 * ca, 1.1 + 0.2 * a + 1.5 * ca};
}

}  // namespace

TEST(Infer, PosteriorIntervalsCoverTheTruthAsOftenAsTheyClaim) {
  // Truths drawn from the prior (uniform in a/ell and ln Ca over the database), measured with
  // Gaussian errors: calibrated intervals hold them 68.3 % and 95.4 % of the time whatever the
  // shape of the likelihood; linear propagation at the best point does not where it is skewed.
  DatabaseModel db = database("infer_db_cover", curved);
  Deviates r;
  const int n = 120;
  int in1[3] = {}, in2[3] = {}, answered = 0;
  for (int k = 0; k < n; ++k) {
    const double a = 0.72 + 0.46 * r.uniform();
    const double ca = 0.006 * std::pow(0.09 / 0.006, r.uniform());
    const MetricVector m = curved(a, ca);
    InferInput in = measured({m[kLength] + 0.02 * r.normal(), m[kApparentSize] + 0.01 * r.normal()},
                             0.02, 0.01);
    const double vo = m[kVelocityRatio] * 1e-3;
    in.velocity = {vo * (1 + 0.01 * r.normal()), 0.01 * vo};
    in.viscosity = {1.0, 0.0};
    const InferResult res = infer(db, in);
    if (res.status != "ok" && res.status != "ill_posed") continue;
    ++answered;
    ASSERT_EQ(res.interval_method, "posterior");
    const std::array<const std::array<double, 4>*, 3> iv = {&res.a_interval, &res.ca_interval,
                                                            &res.shear_modulus_interval};
    const double truth[3] = {a, ca, 1e-3 / ca};
    for (int q = 0; q < 3; ++q) {
      in1[q] += (*iv[q])[0] <= truth[q] && truth[q] <= (*iv[q])[1];
      in2[q] += (*iv[q])[2] <= truth[q] && truth[q] <= (*iv[q])[3];
    }
  }
  ASSERT_GE(answered, n * 9 / 10);
  // Binomial spread of a fraction over 120 draws: 0.043 at 0.683, 0.019 at 0.954. The
  // database's interpolation error, which widens every interval a little, lifts the fractions
  // (measured 0.68, 0.77, 0.78 and 0.99, 0.98, 0.97 for a/ell, Ca, G_s); linear propagation on
  // the same draws held G_s inside its two-sigma interval 86 % of the time.
  for (int q = 0; q < 3; ++q) {
    EXPECT_GE(double(in1[q]) / answered, 0.60) << "quantity " << q;
    EXPECT_LE(double(in1[q]) / answered, 0.82) << "quantity " << q;
    EXPECT_GE(double(in2[q]) / answered, 0.91) << "quantity " << q;
  }
}
