#include "compare/inverse/infer.hpp"

#include <chrono>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "axisym/run.hpp"
#include "compare/cases/results.hpp"
#include "compare/inverse/posterior.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

const char* const kColumn[kInferMetrics] = {"length", "apparent_size_ratio", "axial_length",
                                            "velocity"};
const char* const kLabel[kInferMetrics] = {"L/ell", "a_app/ell", "L_a/ell", "v_O/V"};

}  // namespace

namespace {

// The profile columns of database.csv (sweep.cpp): y at theta / pi = k / (kProfileSamples - 1),
// then z.
std::vector<std::string> profile_columns() {
  std::vector<std::string> c;
  for (const char* yz : {"y", "z"})
    for (int k = 0; k < kProfileSamples; ++k)
      c.push_back("profile_" + std::string(yz) + "_" + std::to_string(k));
  return c;
}

bool has_column(const fs::path& file, const std::string& name) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split_csv_line(line);
  return std::find(head.begin(), head.end(), name) != head.end();
}

}  // namespace

DatabaseModel::DatabaseModel(const fs::path& file) : file_(file) {
  const std::vector<std::string> columns(std::begin(kColumn), std::end(kColumn));
  const Database db = read_database(file, columns);
  for (const DatabaseSeries& s : db.series) rows_ += s.ca.size();
  try {
    metrics_ = std::make_unique<GridTable>(db, columns);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + " has " + e.what());
  }
  // A database collected before the profile columns has none: contour inference refuses it.
  // Nor one with a charted row whose profile is missing (a run that wrote none).
  if (has_column(file, "profile_y_0")) try {
      const std::vector<std::string> pc = profile_columns();
      profiles_ = std::make_unique<GridTable>(read_database(file, pc), pc);
    } catch (const std::runtime_error&) {
      profiles_.reset();
    }
}

std::optional<MetricVector> DatabaseModel::at(double a, double ca) {
  ++evaluations_;
  const auto v = metrics_->at(a, ca);
  if (!v) return std::nullopt;
  MetricVector m;
  std::copy(v->begin(), v->end(), m.begin());
  return m;
}

MetricVector DatabaseModel::model_error(double a, double ca) const {
  const std::vector<double> e = metrics_->error_near(a, ca);
  MetricVector m;
  std::copy(e.begin(), e.end(), m.begin());
  return m;
}

MetricVector DatabaseModel::interpolation_error() const {
  MetricVector m;
  std::copy(metrics_->largest_error().begin(), metrics_->largest_error().end(), m.begin());
  return m;
}

std::optional<std::vector<double>> DatabaseModel::profile_at(double a, double ca) {
  if (!profiles_) return std::nullopt;
  return profiles_->at(a, ca);
}

std::vector<double> DatabaseModel::profile_error(double a, double ca) const {
  if (!profiles_) return {};
  // A sample's error as a distance: the larger of its y and z errors.
  const std::vector<double> e = profiles_->error_smooth(a, ca);
  const std::size_t k = e.size() / 2;
  std::vector<double> d(k);
  for (std::size_t i = 0; i < k; ++i) d[i] = std::max(e[i], e[k + i]);
  return d;
}

std::array<double, 4> DatabaseModel::domain() const {
  return metrics_->domain();
}

std::string DatabaseModel::name() const {
  return "database " + file_.string() + " (" + std::to_string(rows_) +
         " charted cases: steady, or stationary in folds; interpolated)";
}

std::vector<std::array<double, 2>> DatabaseModel::search_points() const {
  const std::array<double, 4> d = domain();
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j)
      p.push_back({d[0] + (d[1] - d[0]) * i / 40.0,
                   d[2] * std::pow(d[3] / d[2], j / 40.0)});  // Ca spaced by ratio
  return p;
}

AxisymModel::AxisymModel(const common::Scene& base, std::shared_ptr<DatabaseModel> start,
                         int max_solves)
    : base_(base), start_(std::move(start)), max_solves_(max_solves) {}

std::optional<MetricVector> AxisymModel::at(double a, double ca) {
  for (const auto& [key, value] : cache_)
    if (key[0] == a && key[1] == ca) return value;
  if (!exhausted().empty()) return std::nullopt;
  ++evaluations_;
  const auto start = std::chrono::steady_clock::now();
  common::Scene s = base_;
  s.size_ratio = a, s.ca = ca;
  s.steady_solve = true, s.quiet = true;
  std::optional<MetricVector> m;
  if (!common::validate(s)) {
    const common::RunResult r = axisym::run(s);
    if (r.outcome == common::Outcome::Steady)
      m = MetricVector{r.metrics.length, r.metrics.apparent_size_ratio, r.metrics.axial_length,
                       r.velocity};
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  cache_.push_back({{a, ca}, m});
  return m;
}

std::string AxisymModel::exhausted() const {
  if (evaluations_ < max_solves_ && seconds_ < kMaxSeconds) return {};
  char why[200];
  std::snprintf(why, sizeof why,
                "the direct fit stopped at its budget (%d steady solves in %.0f s; at most %d "
                "or %.0f s) without an answer",
                evaluations_, seconds_, max_solves_, kMaxSeconds);
  return why;
}

std::array<double, 4> AxisymModel::domain() const {
  return {0.5, 1.3, 1e-3, 0.3};
}

std::string AxisymModel::name() const {
  return "the axisymmetric model solved at each (a/ell, Ca) (steady solve, level " +
         std::to_string(base_.mesh) + ")" +
         (start_ ? ", started from " + start_->name() : std::string());
}

std::vector<std::array<double, 2>> AxisymModel::search_points() const {
  if (start_) return start_->search_points();
  std::vector<std::array<double, 2>> p;
  for (double a : {0.7, 0.85, 1.0, 1.1})
    for (double ca : {0.01, 0.03, 0.06, 0.1}) p.push_back({a, ca});
  return p;
}

namespace {

// The weighted residuals of the given metrics at (a, Ca), or nullopt outside the model.
// Steps of the difference quotients, in a/ell and ln Ca.
constexpr double kStepA = 2e-3, kStepLnCa = 2e-3;

double beside(double x, double h, double hi) {
  return x + h <= hi ? x + h : x - h;
}

double rms(const Eigen::VectorXd& r) {
  return std::sqrt(r.squaredNorm() / double(r.size()));
}

struct Fit {
  ForwardModel& model;
  const InferInput& in;
  std::vector<int> used;    // metric indices measured
  std::array<double, 4> d;  // the model's domain

  // The metrics' weights are those at (wa, wca) when given: a difference quotient must not see
  // their model error jump where a step crosses a grid line.
  // With a contour, its points' residuals follow the metrics' (contour.hpp), and one more
  // element, the square root of their likelihood's normalisation (sum of ln(sigma^2 / s^2), s the
  // measurement's error alone): -2 ln L is then the squared norm. Without it the fit is drawn
  // to where the model's error is largest (next to an a/ell's last steady Ca, where the
  // profile's leave-one-out error is several pixels): 40 points divided by a larger sigma fit
  // better. Their model error is continuous in (a, Ca), so it stays at (a, Ca).
  std::optional<Eigen::VectorXd> residual(double a, double ca, ForwardModel& m,
                                          std::optional<std::array<double, 2>> w = {}) const {
    const std::optional<MetricVector> f = m.at(a, ca);
    if (!f) return std::nullopt;
    const double wa = w ? (*w)[0] : a, wca = w ? (*w)[1] : ca;
    const Eigen::VectorXd r = residual_of(*f, m.model_error(wa, wca));
    if (!in.contour) return r;
    const std::optional<std::vector<double>> p = m.profile_at(a, ca);
    if (!p) return std::nullopt;
    double norm = 0;
    const std::vector<double> c =
        contour_residuals(profile_curve(*p), *in.contour, m.profile_error(a, ca), nullptr, &norm);
    Eigen::VectorXd all(r.size() + long(c.size()) + 1);
    all << r, Eigen::Map<const Eigen::VectorXd>(c.data(), long(c.size())), std::sqrt(norm);
    return all;
  }
  // The measurements' part of a residual vector: without the contour's normalisation.
  Eigen::VectorXd measured_part(const Eigen::VectorXd& r) const {
    return in.contour ? Eigen::VectorXd(r.head(r.size() - 1)) : r;
  }
  double misfit(const Eigen::VectorXd& r) const { return rms(measured_part(r)); }
  // sum of ln(sigma^2 / s^2) over the metrics' residuals at (a, Ca): sigma the residual's whole
  // uncertainty, s the measurement's alone. It is what the Gaussian likelihood's normalisation
  // adds to chi^2 in -2 ln L (up to a constant of the measurements): the model's own error
  // widens the likelihood, and the evidence must charge for it, else a database that claims a
  // larger error (a worse-known law) wins by it (posterior.hpp). The contour's is in the
  // residual itself.
  double log_det(double a, double ca, ForwardModel& m) const {
    const MetricVector e = m.model_error(a, ca);
    double sum = 0;
    for (const int k : used) {
      const Measured& y = in.metric[k];
      const double s2 = y.error * y.error + std::pow(1e-6 * std::max(1.0, std::abs(y.value)), 2);
      sum += std::log1p(e[k] * e[k] / s2);
    }
    return sum;
  }
  // What was fitted, for the messages.
  std::string measured() const {
    const std::string points =
        in.contour ? std::to_string(in.contour->size()) + " contour points" : "";
    if (used.empty()) return points;
    const std::string m = std::to_string(used.size()) + " measurement(s)";
    return points.empty() ? m : m + " and " + points;
  }
  // The same for the model's metrics f and errors e at the point.
  Eigen::VectorXd residual_of(const MetricVector& f, const MetricVector& e) const {
    Eigen::VectorXd r(used.size());
    for (std::size_t i = 0; i < used.size(); ++i) {
      const int k = used[i];
      const Measured& y = in.metric[k];
      const double sigma = std::sqrt(y.error * y.error + e[k] * e[k] +
                                     std::pow(1e-6 * std::max(1.0, std::abs(y.value)), 2));
      r[i] = (f[k] - y.value) / sigma;
    }
    return r;
  }

  // Forward differences (each evaluation of a solved model costs seconds; the point itself
  // is cached) of steps kStepA, kStepLnCa, on the other side at the domain's upper edge or
  // where the forward point has no steady shape.
  bool jacobian(double a0, double ca0, Eigen::MatrixXd& J) const {
    const std::array<double, 2> w{a0, ca0};
    double a2 = beside(a0, kStepA, d[1]);
    double c2 = std::exp(beside(std::log(ca0), kStepLnCa, std::log(d[3])));
    const auto r0 = residual(a0, ca0, model, w);
    auto ra = residual(a2, ca0, model, w), rc = residual(a0, c2, model, w);
    // At the last steady Ca of an a/ell (the database's rows end at different Ca; a solved
    // model has no steady shape above Ca_max) the other side.
    if (!ra) a2 = a0 - kStepA, ra = residual(a2, ca0, model, w);
    if (!rc) c2 = ca0 * std::exp(-kStepLnCa), rc = residual(a0, c2, model, w);
    if (!r0 || !ra || !rc) return false;
    J.resize(r0->size(), 2);
    J.col(0) = (*ra - *r0) / (a2 - a0);
    J.col(1) = (*rc - *r0) / (std::log(c2) - std::log(ca0));
    return true;
  }

  // The best point of the first search (the database's, for a solved model with one) into
  // (a, ca); its squared residual, infinite when the model answered nowhere.
  // Into `starts` (when given), the search points that begin other fits: the best points of
  // regions a tenth of the domain apart in a/ell or ln Ca, at most kStarts, best first.
  double search(double& a, double& ca, std::vector<std::array<double, 3>>* starts = nullptr) const {
    std::vector<std::array<double, 3>> all;
    for (const auto& p : model.search_points()) {
      const auto r = residual(p[0], p[1], model.search_model());
      if (r) all.push_back({p[0], p[1], r->squaredNorm()});
    }
    if (all.empty()) return INFINITY;
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x[2] < y[2]; });
    a = all[0][0], ca = all[0][1];
    const double wa = 0.1 * (d[1] - d[0]), wc = 0.1 * std::log(d[3] / d[2]);
    for (const auto& p : all) {
      if (!starts || starts->size() >= kStarts) break;
      bool apart = true;
      for (const auto& q : *starts)
        apart = apart && (std::abs(p[0] - q[0]) > wa || std::abs(std::log(p[1] / q[1])) > wc);
      if (apart) starts->push_back(p);
    }
    return all[0][2];
  }
  static constexpr std::size_t kStarts = 6;

  // Levenberg-Marquardt in (a, ln Ca) from (a, ca), whose residual is r; all three updated.
  void levenberg_marquardt(double& a, double& ca, Eigen::VectorXd& r) const {
    Eigen::MatrixXd J;
    double lambda = 1e-3;
    for (int it = 0; it < 40; ++it) {
      if (!jacobian(a, ca, J)) break;
      Eigen::Matrix2d A = J.transpose() * J;
      const Eigen::Vector2d g = J.transpose() * r;
      bool moved = false;
      for (int tries = 0; tries < 8 && !moved; ++tries) {
        Eigen::Matrix2d Ad = A;
        Ad.diagonal() *= 1.0 + lambda;
        const Eigen::Vector2d step = -Ad.ldlt().solve(g);
        const double an = std::clamp(a + step[0], d[0], d[1]);
        const double cn = std::clamp(std::exp(std::log(ca) + step[1]), d[2], d[3]);
        const auto rn = residual(an, cn, model);
        if (rn && rn->squaredNorm() < r.squaredNorm()) {
          // Converged when the step is below 1e-5 (in a/ell and ln Ca), far inside any error:
          // each evaluation of a solved model costs a second or more.
          // Or when the fit is a thousandth of a standard error from the measurements.
          moved =
              (std::abs(an - a) > 1e-5 || std::abs(std::log(cn / ca)) > 1e-5) && misfit(*rn) > 1e-3;
          a = an, ca = cn, r = *rn, lambda = std::max(1e-6, lambda / 4);
          if (!moved) break;
        } else {
          lambda *= 8;
        }
      }
      if (!moved) break;
    }
  }
};

// v_O / V of the model at the answer and its error, through (a, ln Ca) with covariance C,
// and G_s when the viscosity and a velocity were measured.
void velocity_and_modulus(ForwardModel& model, const InferInput& in, const std::array<double, 4>& d,
                          const Eigen::Matrix2d& C, InferResult& res) {
  const double a = res.a, ca = res.ca;
  double a2 = beside(a, kStepA, d[1]);
  double c2 = std::exp(beside(std::log(ca), kStepLnCa, std::log(d[3])));
  const auto f0 = model.at(a, ca);
  auto fa = model.at(a2, ca), fc = model.at(a, c2);
  if (!fa) a2 = a - kStepA, fa = model.at(a2, ca);  // as in jacobian: the other side
  if (!fc) c2 = ca * std::exp(-kStepLnCa), fc = model.at(a, c2);
  if (f0 && fa && fc) {
    // g = ln(v Ca): var(g) = grad^T C grad, with d ln Ca / d ln Ca = 1.
    const Eigen::Vector2d gv(
        (std::log((*fa)[kVelocityRatio]) - std::log((*f0)[kVelocityRatio])) / (a2 - a),
        (std::log((*fc)[kVelocityRatio]) - std::log((*f0)[kVelocityRatio])) /
            (std::log(c2) - std::log(ca)));
    // Plus the model's own error of v_O / V there (the database's interpolation error).
    const double ev = model.model_error(a, ca)[kVelocityRatio] / res.velocity_ratio;
    res.velocity_ratio_error = res.velocity_ratio * std::sqrt(gv.dot(C * gv) + ev * ev);
    const Eigen::Vector2d gs = gv + Eigen::Vector2d(0.0, 1.0);
    const double rel_model = std::sqrt(gs.dot(C * gs) + ev * ev);
    // G_s = mu V / Ca, V measured or v_O / (v_O / V) of the model (eqs. 4.4-4.5).
    if (in.viscosity.given() && (in.velocity.given() || in.mean_velocity.given())) {
      const double mu = in.viscosity.value;
      const double rel_mu = in.viscosity.error / mu;
      if (in.mean_velocity.given()) {
        const double V = in.mean_velocity.value;
        res.shear_modulus = mu * V / ca;
        const double rel_ca = res.ca_error / ca;
        res.shear_modulus_error =
            res.shear_modulus *
            std::sqrt(rel_mu * rel_mu + std::pow(in.mean_velocity.error / V, 2) + rel_ca * rel_ca);
      } else {
        const double vo = in.velocity.value;
        res.shear_modulus = mu * vo / (res.velocity_ratio * ca);
        res.shear_modulus_error =
            res.shear_modulus * std::sqrt(rel_mu * rel_mu + std::pow(in.velocity.error / vo, 2) +
                                          rel_model * rel_model);
      }
    }
  }
}

}  // namespace

namespace {

// The posterior's intervals (posterior.hpp) of a fast model into res: a/ell and Ca now, G_s
// (when measured velocities give it) after velocity_and_modulus; the errors become half the
// 68 % intervals.
GridPosterior posterior_intervals(const Fit& fit, const InferInput& in, InferResult& res) {
  const bool modulus = in.viscosity.given() && (in.velocity.given() || in.mean_velocity.given());
  const bool measured_v = in.mean_velocity.given();
  auto ln_gs = [&](double ratio, double ca) {
    if (!modulus) return 0.0;
    return measured_v ? std::log(in.viscosity.value * in.mean_velocity.value / ca)
                      : std::log(in.viscosity.value * in.velocity.value / (ratio * ca));
  };
  const PosteriorPoint f = [&](double a, double ln_ca) -> std::optional<std::array<double, 3>> {
    const double ca = std::exp(ln_ca);
    const auto m = fit.model.at(a, ca);
    const auto r = m ? fit.residual(a, ca, fit.model) : std::nullopt;
    if (!r) return std::nullopt;
    return std::array<double, 3>{r->squaredNorm(), ln_gs((*m)[kVelocityRatio], ca),
                                 fit.log_det(a, ca, fit.model)};
  };
  // The spread of ln G_s at a point: mu's, v_O's or V's, and the model's error of v_O / V.
  double s2 = modulus ? std::pow(in.viscosity.error / in.viscosity.value, 2) : 0.0;
  if (modulus && measured_v) s2 += std::pow(in.mean_velocity.error / in.mean_velocity.value, 2);
  if (modulus && !measured_v && res.velocity_ratio > 0)
    s2 += std::pow(in.velocity.error / in.velocity.value, 2) +
          std::pow(fit.model.model_error(res.a, res.ca)[kVelocityRatio] / res.velocity_ratio, 2);
  const std::array<double, 4> box{fit.d[0], fit.d[1], std::log(fit.d[2]), std::log(fit.d[3])};
  const GridPosterior g = grid_posterior(f, box, std::sqrt(s2));
  if (!g.valid) return g;
  res.interval_method = "posterior";
  res.log_evidence = g.log_evidence;
  for (const auto& q : g.fine) res.posterior_grid.push_back({q[0], std::exp(q[1]), q[2]});
  res.a_interval = {g.a.lo1, g.a.hi1, g.a.lo2, g.a.hi2};
  res.ca_interval = {std::exp(g.ln_ca.lo1), std::exp(g.ln_ca.hi1), std::exp(g.ln_ca.lo2),
                     std::exp(g.ln_ca.hi2)};
  res.a_error = 0.5 * (g.a.hi1 - g.a.lo1);
  res.ca_error = 0.5 * (res.ca_interval[1] - res.ca_interval[0]);
  return g;
}

// The errors of a/ell and Ca into res: linear propagation's from the covariance C of (a, ln Ca),
// replaced by the posterior's where the model answers fast (unless `method` says linear).
GridPosterior errors(const Fit& fit, const InferInput& in, const Eigen::Matrix2d& C,
                     IntervalMethod method, InferResult& res) {
  res.a_error = std::sqrt(C(0, 0));
  res.ca_error = res.ca * std::sqrt(C(1, 1));
  res.interval_method = "linear propagation";
  if (!fit.model.answers_fast() || method != IntervalMethod::Automatic) return {};
  return posterior_intervals(fit, in, res);
}

// G_s's interval from the posterior into res (after velocity_and_modulus set G_s).
void modulus_interval(const GridPosterior& g, InferResult& res) {
  if (!g.valid || !std::isfinite(res.shear_modulus)) return;
  res.shear_modulus_interval = {std::exp(g.ln_gs.lo1), std::exp(g.ln_gs.hi1), std::exp(g.ln_gs.lo2),
                                std::exp(g.ln_gs.hi2)};
  res.shear_modulus_error = 0.5 * (res.shear_modulus_interval[1] - res.shear_modulus_interval[0]);
}

// (J^T J)^-1 of the weighted residuals' Jacobian J, infinite where J is missing or singular;
// smin: J's smallest singular value (0 without J).
Eigen::Matrix2d covariance(const Eigen::MatrixXd& J, bool have_j, double& smin) {
  smin = have_j ? Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff() : 0.0;
  if (!have_j || smin <= 0) return Eigen::Matrix2d::Constant(INFINITY);
  return (J.transpose() * J).inverse();
}

// The profile at the answer and how the contour sits on it, into res.
void fitted_contour(ForwardModel& model, const Contour& c, InferResult& res) {
  const std::optional<std::vector<double>> p = model.profile_at(res.a, res.ca);
  if (!p) return;
  res.fitted_profile = *p;
  Contour unit = c;
  unit.error = 1.0;  // the residuals are then the distances
  const std::vector<double> d = contour_residuals(profile_curve(*p), unit, {}, &res.contour_shift);
  double s = 0;
  for (double v : d) s += v * v;
  res.contour_rms = std::sqrt(s / double(d.size()));
}

// Fits from the search's other starts (a fast model: a database answers in microseconds): the
// best of all becomes (a, ca, r), and the others that fit as well as a 99.7 % region allows
// (chi^2 within kOtherSolution of the best, RMS misfit at most 3) and lie apart from it go to
// res.other_solutions. Where the measurements barely constrain the shape (no errors given to a
// database's own row), one (L, a_app, v) can be met at two (a/ell, Ca).
// `starts`: those of the first search (Fit::search), the first already fitted.
void other_solutions(const Fit& fit, std::vector<std::array<double, 3>> starts, double& a,
                     double& ca, Eigen::VectorXd& r, InferResult& res) {
  constexpr double kOtherSolution = 11.8;  // chi^2 of 99.73 % for two parameters
  std::vector<std::array<double, 2>> found{{a, ca}};
  std::vector<Eigen::VectorXd> fits{r};
  // And the grid points that fit better than the first fit: an answer in a corner of the
  // charted domain (the last steady Ca of an a/ell) is one a fit may not reach from inside.
  for (const auto& p : fit.model.grid_points())
    if (const auto rp = fit.residual(p[0], p[1], fit.model);
        rp && rp->squaredNorm() < r.squaredNorm() - 0.01)
      starts.push_back({p[0], p[1], rp->squaredNorm()});
  for (std::size_t k = 1; k < starts.size(); ++k) {
    double ka = starts[k][0], kc = starts[k][1];
    std::optional<Eigen::VectorXd> kr = fit.residual(ka, kc, fit.model);
    if (!kr) continue;
    fit.levenberg_marquardt(ka, kc, *kr);
    found.push_back({ka, kc}), fits.push_back(*kr);
  }
  // Another fit replaces the first only if it is better by more than a hundredth of chi^2:
  // along a flat valley (Ca undetermined) the first stays, and the verdict does not depend
  // on which of equal fits the starts found.
  std::size_t best = 0;
  for (std::size_t k = 1; k < fits.size(); ++k)
    if (fits[k].squaredNorm() < fits[best].squaredNorm() - 0.01) best = k;
  a = found[best][0], ca = found[best][1], r = fits[best];
  for (std::size_t k = 0; k < fits.size(); ++k) {
    if (k == best || fits[k].squaredNorm() > r.squaredNorm() + kOtherSolution ||
        fit.misfit(fits[k]) > 3)
      continue;
    bool apart = std::abs(found[k][0] - a) > 0.005 || std::abs(std::log(found[k][1] / ca)) > 0.05;
    for (const auto& o : res.other_solutions)
      apart = apart && (std::abs(found[k][0] - o[0]) > 0.005 ||
                        std::abs(std::log(found[k][1] / o[1])) > 0.05);
    if (apart) res.other_solutions.push_back({found[k][0], found[k][1], fit.misfit(fits[k])});
  }
}

// Another solution inside the answer's own 95 % intervals (two standard uncertainties where
// the errors are linear) is part of its region, not another answer.
void drop_solutions_inside(InferResult& res) {
  const bool posterior = std::isfinite(res.a_interval[2]) && std::isfinite(res.ca_interval[2]);
  const double a0 = posterior ? res.a_interval[2] : res.a - 2 * res.a_error,
               a1 = posterior ? res.a_interval[3] : res.a + 2 * res.a_error,
               c0 = posterior ? res.ca_interval[2] : res.ca - 2 * res.ca_error,
               c1 = posterior ? res.ca_interval[3] : res.ca + 2 * res.ca_error;
  std::erase_if(res.other_solutions, [&](const std::array<double, 3>& o) {
    return o[0] >= a0 && o[0] <= a1 && o[1] >= c0 && o[1] <= c1;
  });
}

// The verdicts that give no number (exit 3), into res: the best fit on the domain's edge and
// missing the data (outside_database), an undetermined Ca or a/ell (ill_posed), a misfit above
// 3 (no_solution). J: the weighted residuals' Jacobian at the answer (have_j), smin its
// smallest singular value.
bool refused(const Fit& fit, const Eigen::MatrixXd& J, bool have_j, double smin, InferResult& res) {
  const std::array<double, 4>& d = fit.d;
  const double a = res.a, ca = res.ca;
  const ForwardModel& model = fit.model;
  const bool on_edge =
      a <= d[0] + 1e-9 || a >= d[1] - 1e-9 || ca <= d[2] * (1 + 1e-9) || ca >= d[3] * (1 - 1e-9);
  char msg[400];
  if (on_edge && res.misfit > 1.0) {
    res.status = "outside_database";
    std::snprintf(msg, sizeof msg,
                  "the measurements lie outside what %s covers (a/ell in [%.3g, %.3g], Ca in "
                  "[%.3g, %.3g]): the closest point, a/ell = %.3g, Ca = %.3g on its edge, misses "
                  "them by %.1f standard errors",
                  model.name().c_str(), d[0], d[1], d[2], d[3], a, ca, res.misfit);
    res.message = msg;
    return true;
  }
  if (!have_j || smin <= 0 || !(res.ca_error < 0.5 * ca) || !(res.a_error < 0.1 * a)) {
    res.status = "ill_posed";
    const double dl = have_j ? J(0, 1) : NAN;  // d(L residual)/d ln Ca
    std::snprintf(msg, sizeof msg,
                  "the measurements do not determine Ca and a/ell here (near a/ell = %.3g, "
                  "Ca = %.3g: Ca +- %.0f %%, a/ell +- %.3g; the shape barely changes with Ca, "
                  "d(%s)/d(ln Ca) = %.3g standard errors): measure L_a or the velocity ratio too, "
                  "or with smaller errors",
                  a, ca, 100 * res.ca_error / ca, res.a_error,
                  fit.used.empty() ? "contour" : kLabel[fit.used[0]], dl);
    res.message = msg;
    return true;
  }
  if (res.misfit > 3.0) {
    res.status = "no_solution";
    std::snprintf(msg, sizeof msg,
                  "no (a/ell, Ca) of %s reproduces the measurements within their errors: the "
                  "best, a/ell = %.4g, Ca = %.4g, misses them by %.1f standard errors (RMS)",
                  model.name().c_str(), a, ca, res.misfit);
    res.message = msg;
    return true;
  }
  return false;
}

// A model whose budget of solves ran out gives no answer: no_solution, and why.
bool budget_spent(const ForwardModel& model, InferResult& res) {
  const std::string why = model.exhausted();
  if (why.empty()) return false;
  res.status = "no_solution";
  res.message = why;
  res.evaluations = model.evaluations();
  return true;
}

}  // namespace

InferResult infer(ForwardModel& model, const InferInput& in, IntervalMethod method) {
  InferResult res;
  res.model = model.name();
  const std::array<double, 4> d = model.domain();
  Fit fit{model, in, {}, d};
  for (int k = 0; k < kInferMetrics; ++k)
    if (in.metric[k].given()) fit.used.push_back(k);
  if (in.contour && !model.has_profiles()) {
    res.status = "outside_database";
    res.message = model.name() + " has no profiles to fit a contour to";
    return res;
  }

  double a = NAN, ca = NAN;
  std::vector<std::array<double, 3>> starts;  // a fast model's: fits from several places
  const double best = fit.search(a, ca, model.answers_fast() ? &starts : nullptr);
  if (!std::isfinite(best)) {
    res.status = "outside_database";
    res.message = "the model gives no steady shape anywhere in its search";
    return res;
  }
  std::optional<Eigen::VectorXd> r0 = fit.residual(a, ca, model);
  if (!r0 && budget_spent(model, res)) return res;
  if (!r0) {
    res.status = "no_solution";
    res.message = model.name() + " gives no steady shape at the start of the search";
    return res;
  }
  Eigen::VectorXd r = *r0;
  fit.levenberg_marquardt(a, ca, r);
  if (budget_spent(model, res)) return res;
  if (model.answers_fast()) other_solutions(fit, std::move(starts), a, ca, r, res);
  res.a = a, res.ca = ca, res.misfit = fit.misfit(r), res.chi2 = r.squaredNorm();
  if (const auto f = model.at(a, ca)) res.fitted = *f;
  res.velocity_ratio = res.fitted[kVelocityRatio];
  res.evaluations = model.evaluations();

  // Uncertainty: C = (J^T J)^-1 of the weighted residuals, in (a, ln Ca).
  Eigen::MatrixXd J;
  const bool have_j = fit.jacobian(a, ca, J);
  double smin = 0.0;
  const Eigen::Matrix2d C = covariance(J, have_j, smin);
  const GridPosterior posterior = errors(fit, in, C, method, res);
  drop_solutions_inside(res);
  if (refused(fit, J, have_j, smin, res)) return res;
  velocity_and_modulus(model, in, d, C, res);
  modulus_interval(posterior, res);
  if (in.contour) fitted_contour(model, *in.contour, res);
  res.evaluations = model.evaluations();
  res.status = "ok";
  char msg[200];
  std::snprintf(msg, sizeof msg, "fitted %s with %.2f standard errors (RMS)",
                fit.measured().c_str(), res.misfit);
  res.message = msg;
  return res;
}

}  // namespace capsule::compare
