#include <cmath>
#include <nlohmann/json.hpp>

#include "common/run/fault_seam.hpp"
#include "common/run/run_result.hpp"
#include "common/run/version.hpp"

namespace capsule::common {

namespace {

// JSON has no NaN/Inf: a non-finite number is written as null, never as a bogus value.
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json intervals(const std::vector<Interval>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const Interval& i : v) a.push_back({number(i.lo), number(i.hi)});
  return a;
}

// `--steady`: the solve (residuals in V), the stability check and the verification run.
nlohmann::json steady_solve_json(const SteadySolveReport& p) {
  const SteadySolveResult& s = p.solve;
  nlohmann::json ev = nlohmann::json::array();
  for (const std::complex<double>& e : s.stability.eigenvalues)
    ev.push_back({number(e.real()), number(e.imag())});
  return {{"first_guess", p.first_guess},
          {"converged", s.converged},
          {"note", s.note},
          {"residual", number(s.residual)},
          {"shape_residual", number(s.shape_residual)},
          {"pseudo_time_steps", s.pseudo_steps},
          {"rejected_steps", s.rejected_steps},
          {"gmres_iterations", s.linear_iterations},
          {"jacobians", s.jacobians},
          {"factorizations", s.factorizations},
          {"rhs_evaluations", s.rhs_evaluations},
          {"wall_seconds", s.wall_seconds},
          {"stability",
           {{"rightmost_eigenvalue", number(s.stability.rightmost)},
            {"threshold", p.stability_threshold},
            {"marginal", p.marginal},
            {"eigenvalues_re_im", ev},
            {"note", s.stability.note},
            {"wall_seconds", number(s.stability.wall_seconds)}}},
          {"verification",
           {{"method", p.verification_method},
            {"perturbation", p.perturbation},
            {"outcome", p.verification},
            {"residual", number(p.verification_residual)},
            {"displacement", number(p.verification_displacement)},
            {"jacobians", p.verification_jacobians},
            {"factorizations", p.verification_factorizations},
            {"wall_seconds", number(p.verification_seconds)},
            {"verified", p.stable}}}};
}

nlohmann::json steady_check_json(const SteadyCheck& c) {
  return {{"method",
           "the steady solve from the time-stepped state the shape criterion accepted, with "
           "its stability check; the fixed point's L, L_a and v relative to the state's are "
           "the change still to come"},
          {"confirmed", c.confirmed},
          {"t", number(c.t)},
          {"residual", number(c.residual)},
          {"rightmost_eigenvalue", number(c.rightmost)},
          {"change_to_come",
           {{"length", number(c.change_length)},
            {"axial_length", number(c.change_axial_length)},
            {"velocity", number(c.change_velocity)}}},
          {"allowed_change", number(c.allowed_change)},
          {"note", c.note},
          {"attempts", c.attempts},
          {"rejected_at", c.rejected_at},
          {"rejected_why", c.rejected_why},
          {"wall_seconds", c.wall_seconds}};
}

nlohmann::json summary(const RunResult& r) {
  const Scene& s = r.scene;
  const ProfileMetrics& m = r.metrics;
  nlohmann::json j;
  j["model"] = name(r.model);
  if (!r.model_reason.empty()) j["model_reason"] = r.model_reason;
  j["pore"] = name(s.pore);
  j["scene"] = name(s.scene);
  j["size_ratio"] = s.size_ratio;
  j["ca"] = s.ca;
  j["law"] = name(s.law);
  if (s.law == LawKind::Skalak) j["skalak_c"] = s.skalak_c;
  j["membrane"] = name(s.membrane);
  j["mesh_level"] = s.mesh;
  j["outcome"] = std::string(outcome_name(r.outcome));
  j["steady_criterion"] = name(s.steady_criterion);
  j["steady_tolerance"] = steady_tolerance(s);
  j["steady_residual"] = number(r.steady_residual);
  j["time"] = number(r.time);
  j["steps"] = r.steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  // Which route, not its counts of Jacobians and LUs (the progress line has them): a resumed
  // run evaluates its Jacobian once more and must still write the uninterrupted run's summary.
  if (!r.linear_solver.empty()) j["time_stepping"] = {{"linear_solver", r.linear_solver}};
  j["wall_seconds"] = r.wall_seconds;
  j["threads"] = r.threads;
  j["time_step"] = s.dt > 0 ? nlohmann::json(s.dt) : nlohmann::json("adaptive");
  j["metrics"] = {{"length", number(m.length)},
                  {"axial_length", number(m.axial_length)},
                  {"velocity", number(r.velocity)},
                  {"extra_pressure_drop", number(r.pressure_drop)},
                  {"area", number(r.area)},
                  {"volume", number(r.volume)},
                  {"apparent_size_ratio", number(m.apparent_size_ratio)},
                  {"tau1_max", number(m.tau1_max)},
                  {"tau2_min", number(m.tau2_min)},
                  {"compression_theta", intervals(m.compression_theta)},
                  {"compression_z", intervals(m.compression_z)}};
  if (s.membrane == MembraneKind::TensionField) {
    j["metrics"]["wrinkled_theta"] = intervals(m.wrinkled_theta);
    j["metrics"]["wrinkled_z"] = intervals(m.wrinkled_z);
  }
  for (const auto& [name, value] : r.extra_metrics) j["metrics"][name] = number(value);
  j["mesh"] = {{"capsule_nodes", r.capsule_nodes},
               {"capsule_elements", r.capsule_elements},
               {"wall_nodes", r.wall_nodes}};
  if (r.wall_element_size > 0) j["mesh"]["wall_element_size"] = r.wall_element_size;
  if (r.folds)
    j["folds"] = {
        {"zone_z", intervals(r.folds->zone_z)},
        {"cross_section_rms", number(r.folds->cross_section_rms)},
        {"at_z", number(r.folds->at_z)},
        {"note",
         "the membrane is hoop-compressed in zone_z: without bending stiffness it buckles at the "
         "mesh scale there (the reference paper's section 5), so the shape in this zone depends "
         "on the mesh and the fold pattern need not be unique; `capsule study folds` measures "
         "it over mesh levels"}};
  if (r.steady_solve) j["steady_solve"] = steady_solve_json(*r.steady_solve);
  if (r.steady_check) j["steady_check"] = steady_check_json(*r.steady_check);
  if (!r.note.empty()) j["note"] = r.note;
  j["version"] = version_string();
  return j;
}

// Non-finite values become NaN in HDF5 only if the run diverged; callers clean profiles.
std::vector<double> finite_or_zero(std::vector<double> v) {
  for (double& x : v)
    if (!std::isfinite(x)) x = 0.0;
  return v;
}

}  // namespace

std::string summary_json(const RunResult& r) {
  return summary(r).dump(2) + "\n";
}

void write_run(const RunResult& r, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  reach(FaultPoint::WritingResults);
  fs::create_directories(dir);
  // The results appear as a set: first the mark of a complete run goes, and every result
  // file this run will not write (another model's cross-section, figures of older data),
  // so that a write phase killed midway leaves a folder without summary.json, never a mix.
  std::error_code ec;
  fs::remove(dir / "summary.json", ec);
  for (const char* stale :
       {"figures.gp", "fig5a.png", "fig5a.pdf", "fig5b.png", "fig5b.pdf", "fig6.png", "fig6.pdf"})
    fs::remove(dir / stale, ec);
  if (r.cross_section.empty()) fs::remove(dir / "cross_section.csv", ec);
  bool xmf = false;
  for (const auto& f : r.extra_files) xmf = xmf || f.first == "result.xmf";
  if (!xmf) fs::remove(dir / "result.xmf", ec);
  const Profile& p = r.profile;
  write_csv(dir / "profile.csv", {"theta_over_pi", "y", "z", "tau1", "tau2"},
            {finite_or_zero(p.theta_over_pi), finite_or_zero(p.y), finite_or_zero(p.z),
             finite_or_zero(p.tau1), finite_or_zero(p.tau2)});

  std::map<std::string, H5Attribute> attrs{{"model", std::string(name(r.model))},
                                           {"pore", std::string(name(r.scene.pore))},
                                           {"scene", std::string(name(r.scene.scene))},
                                           {"law", std::string(name(r.scene.law))},
                                           {"size_ratio", r.scene.size_ratio},
                                           {"ca", r.scene.ca},
                                           {"mesh_level", static_cast<long>(r.scene.mesh)},
                                           {"outcome", std::string(outcome_name(r.outcome))},
                                           {"time", r.time},
                                           {"version", version_string()}};
  std::vector<H5Dataset> sets = r.shape;
  const History& h = r.history;
  for (std::size_t k = 0; k < History::names.size(); ++k) {
    const std::vector<double>& v = *h.columns()[k];
    sets.push_back({std::string("history/") + History::names[k], {v.size()}, finite_or_zero(v)});
  }
  auto prof = [&](const char* name, const std::vector<double>& v) {
    sets.push_back({std::string("profile/") + name, {v.size()}, finite_or_zero(v)});
  };
  prof("theta_over_pi", p.theta_over_pi), prof("y", p.y), prof("z", p.z);
  prof("tau1", p.tau1), prof("tau2", p.tau2);
  write_h5(dir / "result.h5", attrs, sets);
  if (!r.cross_section.empty()) {
    std::vector<double> cx, cy;
    for (const auto& p : r.cross_section) cx.push_back(p[0]), cy.push_back(p[1]);
    write_csv(dir / "cross_section.csv", {"x", "y"}, {cx, cy});
  }
  for (const auto& [name, text] : r.extra_files) write_text_atomic(dir / name, text);
  // summary.json last: its presence marks a complete run folder.
  write_text_atomic(dir / "summary.json", summary_json(r));
}

}  // namespace capsule::common
