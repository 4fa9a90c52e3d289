#include "threed/run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "common/run/io.hpp"
#include "common/run/steady_drive.hpp"
#include "threed/cuts.hpp"

namespace capsule::threed {

using std::numbers::pi;

ModelOptions model_options(const common::Scene& s) {
  ModelOptions o;
  o.scene = s.scene == common::SceneKind::Extension ? SceneKind::Extension
            : s.scene == common::SceneKind::Shear   ? SceneKind::Shear
                                                    : SceneKind::Pore;
  if (o.scene == SceneKind::Pore) {
    o.a = s.size_ratio;
    o.wall.shape = s.pore == common::PoreKind::Square ? PoreShape::Square : PoreShape::Circle;
    // Wall resolution follows the capsule level: the paper's 0.14 ell at level 3.
    // Level 1 has level 2's wall: at 0.35 ell its rear fold reached the wall (docs/method.md).
    static const double fine[] = {0.0, 0.2, 0.2, 0.14, 0.1, 0.07};
    o.wall.fine = s.wall_mesh > 0.0 ? s.wall_mesh : fine[s.mesh];
    o.wall.coarse = 1.6 * o.wall.fine;
  }
  o.ca = s.ca;
  o.law.kind = s.law;
  o.law.skalak_c = s.skalak_c;
  o.law.membrane = s.membrane;
  o.level = s.mesh;
  o.volume_correction = true;
  return o;
}

int default_restart_steps(int mesh_level) {
  // About a minute of wall time per segment, so fewer steps where a BDF step costs more
  // (docs/performance.md). A restart keeps the Jacobian but costs a new LU and a BDF order
  // ramp: the price of exact resumption. Level 4 steps by GMRES (KrylovFloatLu), far dearer.
  static const int steps[] = {0, 200, 60, 40, 10, 1};
  return steps[std::clamp(mesh_level, 1, 5)];
}

common::IntegrationDefaults integration_defaults(int mesh_level) {
  // A blocked LU (DenseLu): SUNDIALS' own dense LU is unblocked and dominated the level-2 run.
  return {"3d",
          1e-4,
          1e-6,
          default_restart_steps(mesh_level),
          10000000,
          1000000,
          common::LinearSolver::BlockedLu};
}

namespace {

// The model as the run driver sees it.
class ThreeDDynamics final : public common::Dynamics {
 public:
  explicit ThreeDDynamics(Model& m)
      : m_(m),
        pore_(m.options().scene == SceneKind::Pore),
        // Relative to the discrete initial sphere, so that the P2 geometry error is not counted.
        area0_(surface_area(m.mesh())),
        vol0_(enclosed_volume(m.mesh())),
        zero_tau_(m.mesh().nodes(), Eigen::Matrix3d::Zero()) {
    SurfaceMesh start = m.mesh();
    start.x = m.initial_positions();
    start_volume_ = enclosed_volume(start);
  }
  int state_size() const override { return m_.state_size(); }
  std::vector<double> initial_state() const override {
    const Points x0 = m_.initial_positions();
    return {x0.data(), x0.data() + x0.size()};
  }
  // A shape outside the fluid (or non-finite) is a recoverable failure: an adaptive
  // integrator retries with a smaller step, a fixed-step one stops and the run is `diverged`.
  // Refusing it early also spares the near-singular quadrature a shape that crosses the wall.
  bool rhs(const double* y, double* ydot) override {
    if (!m_.admissible(positions(y))) return false;
    m_.rhs(y, ydot);
    return positions(ydot).allFinite();
  }
  bool jacobian(const double* y, double* jac) override {
    if (!positions(y).allFinite()) return false;
    const Eigen::MatrixXd j = m_.jacobian(positions(y));
    if (!j.allFinite()) return false;
    std::copy(j.data(), j.data() + j.size(), jac);  // both column-major
    return true;
  }
  bool jacobian_float(const double* y, float* jac) override {
    if (!positions(y).allFinite()) return false;
    m_.jacobian_float(positions(y), jac);
    const Eigen::Index n = m_.state_size();
    return Eigen::Map<const Eigen::MatrixXf>(jac, n, n).allFinite();
  }
  std::optional<common::SampleValues> sample(const double* y) override {
    const Points x = positions(y);
    if (!x.allFinite()) return std::nullopt;
    SurfaceMesh m = m_.mesh();
    m.x = x;
    // L and L_a as the summary measures them (DESIGN section 7): on the yz profile, not
    // over the nodes (which differ from it by the fold amplitude).
    const common::ProfileMetrics pm = common::profile_metrics(yz_profile(m, x, zero_tau_, 0.0));
    const bool cut = std::isfinite(pm.length) && std::isfinite(pm.axial_length);
    const double nodes_length = x.col(2).maxCoeff() - x.col(2).minCoeff();
    if (pore_) m_.velocities(x);  // v_O and dP of this shape
    return common::SampleValues{surface_area(m) / area0_,
                                enclosed_volume(m) / vol0_,
                                cut ? pm.length : nodes_length,
                                cut ? pm.axial_length : nodes_length,
                                pore_ ? m_.last_centroid_velocity() : 0.0,
                                pore_ ? m_.last_pressure_drop() : 0.0};
  }
  // The pore moves in the capsule's frame; unbounded scenes in the lab, where the frame is
  // the centroid velocity of the motion itself.
  double normal_velocity(const double* y, const double* ydot) override {
    SurfaceMesh m = m_.mesh();
    m.x = positions(y);
    Points v = positions(ydot);
    if (!pore_) v.rowwise() -= centroid_velocity(m, m.x, v).transpose();
    return v.cwiseProduct(node_normals(m, m.x)).rowwise().sum().cwiseAbs().maxCoeff();
  }
  bool set_ca(double ca) override {
    m_.set_ca(ca);
    return true;
  }
  // Where a run stalls, a node pressed onto the wall is the usual reason: the film under it is
  // thinner than the wall mesh resolves, so nothing holds it off the wall.
  std::string describe_limits(const double* y) const override {
    if (!pore_) return {};
    const Points x = positions(y);
    const WallOptions& w = m_.options().wall;
    double gap = INFINITY, z = 0.0;
    for (int i = 0; i < x.rows(); ++i) {
      const double r = w.shape == PoreShape::Circle
                           ? std::hypot(x(i, 0), x(i, 1))
                           : std::max(std::abs(x(i, 0)), std::abs(x(i, 1)));
      if (1.0 - r < gap) gap = 1.0 - r, z = x(i, 2);
    }
    char line[240];
    std::snprintf(line, sizeof line,
                  "the membrane node nearest the wall is %.2g ell from it (z = %.3f); a gap far "
                  "below the wall's element size (%.3g ell, --wall-mesh) is not resolved",
                  gap, z, w.fine);
    return line;
  }
  long rhs_evaluations() const override { return m_.rhs_evaluations(); }
  // The steady solve of the pore scene: relax the volume to the initial shape's along the
  // volume gradient w (flux_weights) and the centroid to the origin by a uniform translation.
  bool steady_drift(const double* y, double* drift) override {
    if (!pore_) return false;
    SurfaceMesh m = m_.mesh();
    m.x = positions(y);
    if (!m.x.allFinite()) return false;
    const Points w = flux_weights(m, m.x);
    Eigen::Map<Points> d(drift, m.nodes(), 3);
    d = (-(enclosed_volume(m) / start_volume_ - 1.0) * start_volume_ / w.squaredNorm()) * w;
    d.rowwise() -= volume_centroid(m, m.x).transpose();
    return true;
  }
  // d(drift)/dy at a state of the right volume: -w w^T / |w|^2 (the gradient of V is w) and
  // minus the centroid gradient on every node's component: u v of rank 4.
  bool steady_drift_jacobian(const double* y, Eigen::MatrixXd& u, Eigen::MatrixXd& v) override {
    if (!pore_) return false;
    SurfaceMesh m = m_.mesh();
    m.x = positions(y);
    const Points w = flux_weights(m, m.x);
    const std::array<Points, 3> gc = centroid_gradient(m, m.x);
    const Eigen::Index n = 3 * static_cast<Eigen::Index>(m.nodes());
    u = Eigen::MatrixXd::Zero(n, 4), v.resize(4, n);
    v.row(0) = Eigen::Map<const Eigen::RowVectorXd>(w.data(), n);  // row-major: state order
    u.col(0) = v.row(0).transpose() / -w.squaredNorm();
    for (int k = 0; k < 3; ++k) {
      v.row(1 + k) = Eigen::Map<const Eigen::RowVectorXd>(gc[k].data(), n);
      for (Eigen::Index row = k; row < n; row += 3) u(row, 1 + k) = -1.0;
    }
    return true;
  }
  // The circular pore is symmetric about its axis: a rigid rotation about z is neutral.
  std::vector<std::vector<double>> neutral_modes(const double* y) override {
    if (!pore_ || m_.options().wall.shape != PoreShape::Circle) return {};
    const Eigen::Map<const Points> x = positions(y);
    Points rot(x.rows(), 3);
    rot.col(0) = -x.col(1), rot.col(1) = x.col(0), rot.col(2).setZero();
    return {std::vector<double>(rot.data(), rot.data() + rot.size())};
  }

 private:
  Eigen::Map<const Points> positions(const double* y) const { return {y, m_.mesh().nodes(), 3}; }
  Model& m_;
  bool pore_;
  double area0_, vol0_, start_volume_ = 1.0;
  std::vector<Eigen::Matrix3d> zero_tau_;  // the profile cut needs no tensions here
};

// Positions, velocity, load and tension of one shape as result.h5 datasets under `group`.
void append_shape_datasets(std::vector<common::H5Dataset>& out, const std::string& group,
                           const Model& model, const Points& x) {
  const SurfaceMesh& m = model.mesh();
  const auto nsz = static_cast<std::size_t>(m.nodes()),
             esz = static_cast<std::size_t>(m.elements());
  auto flat = [](const Points& p) { return std::vector<double>(p.data(), p.data() + p.size()); };
  std::vector<double> tens;
  for (const Eigen::Matrix3d& tt : model.membrane().node_tensions(x))
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) tens.push_back(tt(i, j));
  if (out.empty()) {
    std::vector<long> tri;
    for (const auto& tr : m.tri)
      for (int k = 0; k < 6; ++k) tri.push_back(tr[k]);
    out.push_back({"triangles", {esz, 6}, {}, tri});
  }
  out.push_back({group + "/nodes", {nsz, 3}, flat(x), {}});
  out.push_back({group + "/velocity", {nsz, 3}, flat(model.velocities(x)), {}});
  out.push_back({group + "/load", {nsz, 3}, flat(model.membrane().load(x)), {}});
  out.push_back({group + "/tension", {nsz, 9}, tens, {}});
}

// Taylor deformation in the shear plane (x, y) from the inertia ellipsoid, and its
// inclination (over pi) to the flow direction.
std::vector<std::pair<std::string, double>> shear_metrics(const SurfaceMesh& m, const Points& x) {
  const InertiaEllipsoid e = inertia_ellipsoid(m, x);
  int k3 = 0;  // the axis closest to the vorticity direction z
  for (int k = 1; k < 3; ++k)
    if (std::abs(e.directions(2, k)) > std::abs(e.directions(2, k3))) k3 = k;
  const int k1 = k3 == 0 ? 1 : 0, k2 = 3 - k1 - k3;
  const double l1 = e.axes[k1], l2 = e.axes[k2];
  double angle = std::atan2(e.directions(1, k1), e.directions(0, k1));
  if (angle < -0.5 * pi) angle += pi;
  if (angle > 0.5 * pi) angle -= pi;
  return {{"taylor_deformation", (l1 - l2) / (l1 + l2)}, {"inclination", angle / pi}};
}

// The compression zones of the final shape wide enough to hold a fold (an element edge:
// half the folds' wavelength) and, in the circular pore, the fold amplitude across the widest one
// (the section there is a circle but for the folds; an inner loop, where the cut also meets
// a rear dimple, is left out).
std::optional<common::FoldReport> folds(const Model& model, const SurfaceMesh& m, const Points& x,
                                        const common::ProfileMetrics& pm, double zc) {
  const double edge = std::sqrt(surface_area(m) / m.elements() * 4.0 / std::sqrt(3.0));
  common::FoldReport f;
  for (const common::Interval& z : pm.compression_z)
    if (z.hi - z.lo >= edge) f.zone_z.push_back(z);
  if (f.zone_z.empty()) return std::nullopt;
  const auto widest = std::max_element(f.zone_z.begin(), f.zone_z.end(),
                                       [](const common::Interval& a, const common::Interval& b) {
                                         return a.hi - a.lo < b.hi - b.lo;
                                       });
  const SceneKind scene = model.options().scene;
  const bool circle = scene == SceneKind::Extension ||
                      (scene == SceneKind::Pore && model.options().wall.shape == PoreShape::Circle);
  if (!circle) return f;
  f.at_z = 0.5 * (widest->lo + widest->hi);
  const double rms = outer_loop_rms(cross_section(m, x, zc + f.at_z));
  if (std::isfinite(rms)) f.cross_section_rms = rms;
  return f;
}

// Profile, metrics and cross-section of the final shape of a run that did not diverge.
void final_shape(const Model& model, const Points& x, common::RunResult& res) {
  SurfaceMesh m = model.mesh();
  m.x = x;
  const std::vector<Eigen::Matrix3d> tau = model.membrane().node_tensions(x);
  const double zc = volume_centroid(m, x).z();
  res.profile = yz_profile(m, x, tau, zc, model.membrane().node_wrinkled(x));
  // tau2 oscillates about zero where the 3D membrane is compressed (section 3.1): the
  // compression zone uses tau2 averaged over about two element sizes.
  const int window = 12;
  res.metrics = common::profile_metrics(res.profile, window);
  const std::string zones =
      "compression zones from tau2 averaged over 12 profile points (about two elements)";
  res.note = res.note.empty() ? zones : res.note + "; " + zones;
  res.cross_section = cross_section(m, x, zc);
  res.folds = folds(model, m, x, res.metrics, zc);
  res.velocity = res.history.velocity.back();
  // No pore, no extra pressure drop: null in summary.json, not 0.
  const bool pore = model.options().scene == SceneKind::Pore;
  res.pressure_drop = pore ? res.history.pressure_drop.back() : NAN;
  res.area = res.history.area.back();
  res.volume = res.history.volume.back();
  if (model.options().scene == SceneKind::Shear) res.extra_metrics = shear_metrics(m, x);
}

// Shape, velocity, load and tension of every snapshot (the last is the final shape of a run
// that did not diverge) as result.h5 datasets, and result.xmf over them.
void snapshot_datasets(const Model& model, const std::vector<common::Snapshot>& snapshots,
                       bool final_is_shape, common::RunResult& res) {
  const int nn = model.mesh().nodes();
  std::vector<std::pair<double, std::string>> grids;
  for (std::size_t k = 0; k < snapshots.size(); ++k) {
    const Points xs = Eigen::Map<const Points>(snapshots[k].state.data(), nn, 3);
    if (!xs.allFinite()) continue;
    const bool last = k + 1 == snapshots.size() && final_is_shape;
    grids.emplace_back(snapshots[k].t,
                       last ? std::string("shape") : "snapshots/" + std::to_string(k));
    append_shape_datasets(res.shape, grids.back().second, model, xs);
  }
  res.extra_files = {
      {"result.xmf", common::xdmf_p2_surfaces("result.h5", nn, model.mesh().elements(), grids)}};
}

}  // namespace

common::RunResult run(const common::Scene& s, const RunControl& control,
                      const common::Checkpoint* from) {
  const auto start = std::chrono::steady_clock::now();
  omp_set_num_threads(s.threads);
  Model model(model_options(s));
  ThreeDDynamics dyn(model);
  common::RunControl c = control;
  c.criteria.steady_criterion = s.steady_criterion;
  c.criteria.steady_tol = common::steady_tolerance(s);
  if (c.criteria.max_length > 1e8) c.criteria.max_length = 12.0;
  if (c.snapshot_interval <= 0.0) c.snapshot_interval = 1.0;
  if (s.quiet) c.progress = nullptr;
  const bool dense_fits = memory_estimate(model_options(s)) <= common::usable_memory_bytes();
  c.time_stepping = dense_fits;

  common::RunResult res;
  res.scene = s;
  res.model = common::ModelKind::ThreeD;
  res.threads = s.threads;
  res.capsule_nodes = model.mesh().nodes();
  res.capsule_elements = model.mesh().elements();
  res.wall_nodes = model.wall().nodes();
  if (s.scene == common::SceneKind::Pore) res.wall_element_size = model_options(s).wall.fine;
  common::Integration how =
      common::integration(integration_defaults(s.mesh), s.t_end, s.dt, control);
  // Where the dense matrices do not fit (level 4), time stepping by GMRES on the single-
  // precision ones (run_checks refuses what fits neither way); `--steady` there solves without
  // time stepping (a verification run by GMRES would add a J_p, an LU and its own steps to the
  // cost of the solve).
  if ((!dense_fits || control.krylov_time_stepping) && !s.steady_solve) {
    how.linear_solver = common::LinearSolver::KrylovFloatLu;
    how.preconditioner_cost = common::SteadySolveOptions{}.jacobian_cost;
    c.time_stepping = true;
  }
  if (c.time_stepping && how.stepper == common::Stepper::Bdf)
    res.linear_solver = how.linear_solver == common::LinearSolver::KrylovFloatLu
                            ? "GMRES, preconditioned by the single-precision LU of I - gamma J"
                            : "dense LU of I - gamma J (single precision)";
  common::DriverResult d = common::drive_scene(dyn, how, c, s, from, res.steady_solve);
  std::vector<common::Snapshot> snapshots = std::move(d.snapshots);
  common::fill_from_driver(res, std::move(d));
  const Points x = Eigen::Map<const Points>(res.state.data(), model.mesh().nodes(), 3);
  const bool finished = res.outcome != common::Outcome::Diverged && x.allFinite();
  if (finished) {
    final_shape(model, x, res);
    snapshots.push_back({res.time, res.state});
  }
  snapshot_datasets(model, snapshots, finished, res);
  res.wall_seconds =
      (from ? from->wall_seconds : 0.0) +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

common::SteadyBranch steady_branch(const common::Scene& s, const std::vector<double>& y_start,
                                   const common::SteadyBranchOptions& o) {
  omp_set_num_threads(s.threads);
  Model model(model_options(s));
  ThreeDDynamics dyn(model);
  return common::continue_steady_branch(dyn, y_start, s.ca, o);
}

common::SteadyStability steady_stability(const common::Scene& s, const std::vector<double>& y,
                                         common::StabilityMethod method) {
  omp_set_num_threads(s.threads);
  Model model(model_options(s));
  ThreeDDynamics dyn(model);
  common::SteadySolveOptions o;
  o.stability_method = method;
  return common::steady_stability(dyn, y, o);
}

}  // namespace capsule::threed
