#include "axisym/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "common/run/steady_drive.hpp"

namespace capsule::axisym {

using std::numbers::pi;

int elements_for_level(int level) {
  return 8 << level;
}

ModelOptions model_options(const common::Scene& s) {
  ModelOptions o;
  o.scene = s.scene == common::SceneKind::Entrance    ? SceneKind::Entrance
            : s.scene == common::SceneKind::Extension ? SceneKind::Extension
                                                      : SceneKind::Pore;
  o.a = s.size_ratio;
  o.ca = s.ca;
  o.law.kind = s.law;
  o.law.skalak_c = s.skalak_c;
  o.law.membrane = s.membrane;
  o.elements = elements_for_level(s.mesh);
  o.entrance_b = s.entrance_b;
  return o;
}

common::Profile profile_of(const Model& m) {
  const Meridian& mer = m.meridian();
  const double zc = mer.centroid_z();
  common::Profile p;
  for (int i = 0; i < mer.nodes(); ++i) {
    const double z = mer.z()[i] - zc, r = mer.r()[i];
    p.theta_over_pi.push_back(std::atan2(r, z) / pi);
    p.y.push_back(r);
    p.z.push_back(z);
    p.tau1.push_back(mer.tau1[i]);
    p.tau2.push_back(mer.tau2[i]);
    const common::MembraneLaw& law = m.options().law;
    if (law.membrane == common::MembraneKind::TensionField)
      p.wrinkled.push_back(
          law.state(mer.lambda1[i], mer.lambda2[i]) == common::TensionState::Taut ? 0.0 : 1.0);
  }
  p.theta_over_pi.front() = 0.0, p.theta_over_pi.back() = 1.0;
  return p;
}

int default_restart_steps(int mesh_level) {
  // About a minute of wall time per segment on one core (a BDF step grows dearer with the
  // level): most runs never restart, a long fine one about once a minute.
  static const int steps[] = {0, 40000, 20000, 8000, 3000, 1000};
  return steps[std::clamp(mesh_level, 1, 5)];
}

common::IntegrationDefaults integration_defaults(int mesh_level) {
  return {"axisym",
          1e-5,
          1e-7,
          default_restart_steps(mesh_level),
          1000000,
          200000,
          common::LinearSolver::SundialsDense};
}

namespace {

bool state_valid(const Model& m) {
  const Meridian& mer = m.meridian();
  for (int i = 0; i < mer.nodes(); ++i) {
    const double z = mer.z()[i], r = mer.r()[i];
    if (!std::isfinite(z) || !std::isfinite(r)) return false;
    const bool axis = i == 0 || i == mer.nodes() - 1;
    if (!axis && (r <= 0.0 || r >= m.wall_radius(z))) return false;  // inverted or through the wall
  }
  return true;
}

// The largest normal velocity of the nodes, |(ydot - frame e_z) . n|, with n = (dr, -dz) /
// |dx/dS| the outward normal of the spline; ydot in the state's layout.
double node_normal_velocity(const Meridian& mer, const double* ydot, double frame) {
  double worst = 0.0;
  const int n = mer.elements();
  for (int i = 0; i <= n; ++i) {
    const MeridianPoint p = i < n ? mer.eval(i, 0.0) : mer.eval(n - 1, 1.0);
    const double vz = (i == 0 ? ydot[0] : i == n ? ydot[2 * n - 1] : ydot[2 * i - 1]) - frame;
    const double vr = i == 0 || i == n ? 0.0 : ydot[2 * i];
    worst = std::max(worst, std::abs(vz * p.dr - vr * p.dz) / std::hypot(p.dz, p.dr));
  }
  return worst;
}

// The model as the run driver sees it.
class AxisymDynamics final : public common::Dynamics {
 public:
  explicit AxisymDynamics(Model& m) : m_(m) {}
  int state_size() const override { return m_.state_size(); }
  std::vector<double> initial_state() const override { return m_.initial_state(); }
  bool rhs(const double* y, double* ydot) override {
    m_.unpack(y);
    if (!state_valid(m_)) return false;
    m_.rhs(y, ydot);
    return std::all_of(ydot, ydot + m_.state_size(), [](double d) { return std::isfinite(d); });
  }
  bool jacobian(const double* y, double* jac) override {
    m_.unpack(y);
    if (!state_valid(m_)) return false;
    Eigen::MatrixXd j;
    m_.jacobian(y, j);
    if (!j.allFinite()) return false;
    std::copy(j.data(), j.data() + j.size(), jac);  // both column-major
    return true;
  }
  std::optional<common::SampleValues> sample(const double* y) override {
    m_.unpack(y);
    if (!state_valid(m_)) return std::nullopt;
    last_ = m_.velocities();
    if (!std::isfinite(last_.centroid)) return std::nullopt;
    const Meridian& mer = m_.meridian();
    const auto [lo, hi] = std::minmax_element(mer.z().begin(), mer.z().end());
    return common::SampleValues{mer.area() / m_.initial_area(),
                                mer.volume() / m_.initial_volume(),
                                *hi - *lo,
                                mer.z().front() - mer.z().back(),
                                last_.centroid,
                                last_.pressure_drop};
  }
  // The pore and extension scenes move in the capsule's frame; the entrance follows the
  // capsule in the lab, at the centroid velocity of the last sample.
  double normal_velocity(const double* y, const double* ydot) override {
    m_.unpack(y);
    const double frame = m_.options().scene == SceneKind::Entrance ? last_.centroid : 0.0;
    return node_normal_velocity(m_.meridian(), ydot, frame);
  }
  // The entrance scene is steady only once the capsule is wholly inside the tube.
  bool counts_for_outcome() const override {
    return m_.options().scene != SceneKind::Entrance || m_.meridian().z().back() > 1.0;
  }
  bool set_ca(double ca) override {
    m_.set_ca(ca);
    return true;
  }
  // Where a run stalls, a node pressed onto the wall is the usual reason (above Ca_max the film
  // thins as the capsule lengthens).
  std::string describe_limits(const double* y) const override {
    if (m_.options().scene == SceneKind::Extension) return {};
    m_.unpack(y);
    const Meridian& mer = m_.meridian();
    double gap = INFINITY, z = 0.0;
    for (int i = 1; i + 1 < mer.nodes(); ++i) {
      const double g = m_.wall_radius(mer.z()[i]) - mer.r()[i];
      if (g < gap) gap = g, z = mer.z()[i];
    }
    if (!std::isfinite(gap)) return {};
    char line[200];
    std::snprintf(line, sizeof line,
                  "the membrane node nearest the wall is %.2g ell from it (z = %.3f)", gap, z);
    return line;
  }
  long rhs_evaluations() const override { return m_.rhs_evaluations(); }
  // The steady solve of the pore scene: the volume relaxed to the initial one along its
  // gradient, the centroid to z = 0 by a uniform axial translation.
  bool steady_drift(const double* y, double* drift) override {
    if (m_.options().scene != SceneKind::Pore) return false;
    m_.unpack(y);
    if (!state_valid(m_)) return false;
    const Meridian& mer = m_.meridian();
    const Eigen::VectorXd g = mer.volume_gradient();  // node components (z_k, r_k)
    const double v0 = m_.initial_volume();
    const double along = -(mer.volume() / v0 - 1.0) * v0 / g.squaredNorm(), zc = mer.centroid_z();
    for (int j = 0; j < m_.state_size(); ++j) {
      const int c = j == 0 ? 0 : j + 1;  // state index -> node component (r_0, r_n left out)
      drift[j] = along * g[c] - (c % 2 == 0 ? zc : 0.0);
    }
    return true;
  }
  const Velocities& last_velocities() const { return last_; }

 private:
  Model& m_;
  Velocities last_;
};

// Profile, metrics and shape datasets of the final state of a run that did not diverge.
void final_shape(const Model& model, const Velocities& vel, common::RunResult& res) {
  res.profile = profile_of(model);
  res.metrics = common::profile_metrics(res.profile);
  res.velocity = vel.centroid;
  // No pore, no extra pressure drop: null in summary.json, not 0.
  res.pressure_drop = model.options().scene == SceneKind::Extension ? NAN : vel.pressure_drop;
  res.area = res.history.area.back();
  res.volume = res.history.volume.back();
  const Meridian& mer = model.meridian();
  const std::size_t nn = mer.nodes();
  std::vector<double> zr(2 * nn), tau(2 * nn);
  for (std::size_t i = 0; i < nn; ++i) {
    zr[2 * i] = mer.z()[i], zr[2 * i + 1] = mer.r()[i];
    tau[2 * i] = mer.tau1[i], tau[2 * i + 1] = mer.tau2[i];
  }
  res.shape.push_back({"shape/meridian_z_r", {nn, 2}, zr});
  res.shape.push_back({"shape/tensions", {nn, 2}, tau});
}

}  // namespace

common::RunResult run(const common::Scene& s, const RunControl& control,
                      const common::Checkpoint* from) {
  const auto start = std::chrono::steady_clock::now();
  Model model(model_options(s));
  AxisymDynamics dyn(model);
  common::RunControl c = control;
  c.criteria.steady_criterion = s.steady_criterion;
  c.criteria.steady_tol =
      common::steady_tolerance(s);  // the scene decides; RunControl holds the rest
  if (c.criteria.max_length > 1e8) c.criteria.max_length = 8.0 * model.options().a + 4.0;
  c.snapshot_interval = 0.0;
  if (s.quiet) c.progress = nullptr;
  // A steady solve is cheap in this model: every steady verdict of a pore run is checked.
  if (s.scene == common::SceneKind::Pore) c.confirm_steady = common::steady_check(dyn);

  common::RunResult res;
  res.scene = s;
  res.model = common::ModelKind::Axisym;
  res.threads = 1;
  res.capsule_nodes = model.meridian().nodes();
  res.capsule_elements = model.meridian().elements();
  res.wall_nodes = model.boundary().size();
  common::DriverResult d = common::drive_scene(
      dyn, common::integration(integration_defaults(s.mesh), s.t_end, s.dt, control), c, s, from,
      res.steady_solve);
  common::fill_from_driver(res, std::move(d));
  // On divergence the last finite shape stays out of the outputs.
  if (res.outcome != common::Outcome::Diverged) final_shape(model, dyn.last_velocities(), res);
  res.wall_seconds =
      (from ? from->wall_seconds : 0.0) +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

common::SteadyStability steady_stability(const common::Scene& s, const std::vector<double>& y,
                                         common::StabilityMethod method) {
  Model model(model_options(s));
  AxisymDynamics dyn(model);
  common::SteadySolveOptions o;
  o.stability_method = method;
  return common::steady_stability(dyn, y, o);
}

common::SteadyBranch steady_branch(const common::Scene& s, const std::vector<double>& y_start,
                                   const common::SteadyBranchOptions& o) {
  Model model(model_options(s));
  AxisymDynamics dyn(model);
  return common::continue_steady_branch(dyn, y_start, s.ca, o);
}

}  // namespace capsule::axisym
