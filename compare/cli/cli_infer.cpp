// capsule infer: a/ell, Ca, v_O / V and G_s from one measured capsule (infer.hpp).
//
// Sample runs (the paper's section 4.4, the small capsule of fig. 13a):
//   capsule infer --pore square --length 1.7 --apparent-size 0.85 --velocity 6.6e-3
//                 --viscosity 1 --length-error 0.02 --apparent-size-error 0.01
//   capsule infer --pore circle --length 2.36 --apparent-size 1.0 --json

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/run/io.hpp"
#include "compare/cases/scene_text.hpp"
#include "compare/cli/cli.hpp"
#include "compare/figures/gnuplot.hpp"
#include "compare/inverse/infer.hpp"
#include "compare/inverse/laws.hpp"
#include "compare/sweep/database.hpp"

namespace capsule::compare {

namespace {

namespace fs = std::filesystem;

// A measured quantity: its option, its error option, the allowed range (open interval), and
// the error assumed when its error option is not given: absolute for lengths (in ell), relative
// for velocities (0: none assumed).
struct Quantity {
  const char* flag;
  const char* help;
  double lo, hi;
  double assumed_error;
  bool relative;
  std::string value, error;
};

// The errors assumed where none is given: infer.hpp, assumed_error.
namespace ae = assumed_error;

class InferCommand final : public Subcommand {
 public:
  explicit InferCommand(CLI::App& parent) {
    app = parent.add_subcommand(
        "infer",
        "a/ell, Ca, v_O / V and the shear modulus G_s of a capsule from its measured steady "
        "profile and velocity (the paper's section 4.4); exit 3 when the measurements give "
        "no answer");
    app->add_option("--pore", pore_,
                    "circle (the axisymmetric model, solved directly) | square "
                    "(the 3D database)")
        ->capture_default_str()
        ->type_name("NAME");
    for (Quantity& q : q_) {
      app->add_option(q.flag, q.value, q.help)->type_name("NUMBER");
      app->add_option(std::string(q.flag) + "-error", q.error,
                      std::string("standard uncertainty of ") + (q.flag + 2) + ", same unit" +
                          (q.assumed_error <= 0.0 ? std::string(" (default 0)")
                           : q.relative           ? " (default 1 % of it)"
                                                  : " (default " + exact_number(q.assumed_error) +
                                              ": a pixel of a 50-pixel ell)"))
          ->type_name("NUMBER");
    }
    app->add_option("--database", database_,
                    "database.csv of capsule sweep (default: data/<pore>_pore/database.csv; for "
                    "the circle, where the search starts if present)")
        ->type_name("FILE");
    app->add_option("--contour", contour_,
                    "the measured edge of the capsule: a CSV whose header names columns z (along "
                    "the axis) and y (across it, from the axis), in ell or, with "
                    "--channel-half-width, in micrometres; fitted whole against the database's "
                    "profiles instead of --length and --apparent-size")
        ->type_name("FILE");
    app->add_option("--contour-error", contour_error_,
                    "standard uncertainty of each contour point, the contour's unit (default "
                    "a pixel of a 50-pixel ell: 0.02 ell)")
        ->type_name("NUMBER");
    app->add_option("--channel-half-width", half_width_,
                    "the channel's half-width ell in micrometres: the contour is in micrometres")
        ->type_name("MICROMETRES");
    app->add_option("--compare-laws", laws_,
                    "square pore: database.csv files of other membrane laws (comma-separated), "
                    "fitted beside --database: which law fits the measurements better, by the "
                    "evidence ratio")
        ->type_name("FILES");
    app->add_option("--mesh", mesh_, "circle: axisymmetric mesh level, 1..5")
        ->capture_default_str()
        ->type_name("INTEGER");
    app->add_flag("--json", json_, "print the answer as JSON (for scripts)");
    app->add_option("--plot", plot_,
                    "square pore: write the answer (infer.json, CSVs) and its figures into this "
                    "folder: the region in (a/ell, Ca) over the chart, the contour over the "
                    "fitted profile")
        ->type_name("FOLDER");
  }

  int execute() override {
    if (pore_ != "circle" && pore_ != "square")
      return input_error("infer", "--pore: " + pore_ + " is not allowed; allowed: circle, square");
    InferInput in;
    if (const int rc = read_contour_option(in)) return rc;
    if (const int rc = read_measurements(in)) return rc;
    const auto level = common::parse_int(mesh_);
    if (!level || *level < 1 || *level > 5)
      return input_error("infer",
                         "--mesh: " + mesh_ + " is not allowed; allowed: an integer in 1..5");
    if (pore_ == "square" && app->count("--mesh") > 0)
      return input_error("infer",
                         "--mesh: with --pore square is not allowed; allowed: --pore circle "
                         "(the database has its own level)");
    const fs::path db = app->count("--database") > 0
                            ? fs::path(database_)
                            : data_dir() / (pore_ + "_pore") / "database.csv";
    if (app->count("--database") > 0 && !fs::exists(db))
      return input_error("infer", "--database: " + db.string() +
                                      " is not allowed; allowed: an existing database.csv of "
                                      "capsule sweep");
    std::shared_ptr<DatabaseModel> database;
    if (pore_ == "square" || fs::exists(db)) {
      try {
        database = std::make_shared<DatabaseModel>(db);
      } catch (const std::exception& e) {
        return input_error("infer",
                           "--database: " + std::string(e.what()) +
                               "; allowed: a database.csv of capsule sweep (one scene, a row per "
                               "case, finite values)");
      }
    }
    if (app->count("--plot") > 0) {
      if (pore_ != "square")
        return input_error("infer",
                           "--plot: with --pore circle is not allowed; allowed: --pore "
                           "square (the region drawn is the posterior over the database)");
      const std::string why = plot_.empty() ? "--plot: \"\" is not allowed; allowed: a folder name"
                                            : out_problem(plot_, &kPlotKind, "--plot");
      if (!why.empty()) return input_error("infer", why);
    }
    if (in.contour && (pore_ != "square" || !database->has_profiles()))
      return input_error("infer",
                         "--contour: with " +
                             (pore_ != "square" ? "--pore circle" : "the database " + db.string()) +
                             " is not allowed; allowed: --pore square with a database "
                             "that has the profile columns (capsule sweep collects "
                             "them)");
    std::unique_ptr<AxisymModel> axisym;
    if (pore_ == "circle") {
      common::Scene s;
      s.model = common::ModelKind::Axisym;
      s.mesh = *level;
      axisym = std::make_unique<AxisymModel>(s, database);
    }
    if (app->count("--compare-laws") > 0) return compare_laws_command(in, database, db);
    const InferResult r = infer(axisym ? static_cast<ForwardModel&>(*axisym) : *database, in);
    print(r, in);
    if (!plot_.empty() && r.status == "ok" && !write_plot(r, in, *database)) return 1;
    return r.status == "ok" ? 0 : 3;
  }

 private:
  // --compare-laws: the measurements against --database and each of the other files; exit 0
  // when a law is named, 3 when the measurements do not tell them apart.
  int compare_laws_command(const InferInput& in, const std::shared_ptr<DatabaseModel>& first,
                           const fs::path& first_file) {
    if (pore_ != "square")
      return input_error("infer",
                         "--compare-laws: with --pore circle is not allowed; allowed: "
                         "--pore square (databases of each law)");
    std::vector<std::unique_ptr<DatabaseModel>> others;
    std::vector<ForwardModel*> models = {first.get()};
    std::vector<std::string> names = {law_name(first_file)};
    for (const std::string& f : split_list(laws_)) {
      try {
        others.push_back(std::make_unique<DatabaseModel>(f));
      } catch (const std::exception& e) {
        return input_error("infer", "--compare-laws: " + std::string(e.what()) +
                                        "; allowed: database.csv files of capsule sweep");
      }
      if (in.contour && !others.back()->has_profiles())
        return input_error("infer", "--compare-laws: " + f +
                                        " is not allowed with --contour; allowed: a database "
                                        "with the profile columns");
      models.push_back(others.back().get()), names.push_back(law_name(f));
    }
    const LawComparison c = compare_laws(models, names, in);
    for (const LawFit& f : c.fits)
      std::printf("%-28s %-16s a/ell = %.4f, Ca = %.4f, chi^2 = %.2f, ln evidence = %.2f\n",
                  f.law.c_str(), f.result.status.c_str(), f.result.a, f.result.ca, f.result.chi2,
                  f.result.log_evidence);
    std::printf("%s\n", c.verdict.c_str());
    return c.distinguishable ? 0 : 3;
  }

  // A database's law (its law column and Skalak C), or its file name.
  static std::string law_name(const fs::path& file) {
    std::ifstream in(file);
    std::string head, row;
    std::getline(in, head), std::getline(in, row);
    const std::vector<std::string> h = split_csv_line(head), v = split_csv_line(row);
    std::string law, c;
    for (std::size_t k = 0; k < h.size() && k < v.size(); ++k) {
      if (h[k] == "law") law = v[k];
      if (h[k] == "skalak_c") c = v[k];
    }
    if (law.empty()) return file.string();
    return law == "skalak" ? law + " (C " + c + ")" : law;
  }

  static std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
      if (!item.empty()) out.push_back(item);
    return out;
  }

  // --contour and its unit and error into in.contour; 0, or the exit status of the refusal.
  int read_contour_option(InferInput& in) {
    auto fail = [](const std::string& m) { return input_error("infer", m); };
    const bool given = app->count("--contour") > 0;
    for (const char* o : {"--contour-error", "--channel-half-width"})
      if (app->count(o) > 0 && !given)
        return fail(std::string(o) + ": without --contour is not allowed; allowed: with --contour");
    if (!given) return 0;
    for (const char* o : {"--length", "--apparent-size"})
      if (app->count(o) > 0)
        return fail(std::string(o) +
                    ": with --contour is not allowed; allowed: one of them (the "
                    "contour holds the length and the apparent size)");
    double width = 0.0;
    if (app->count("--channel-half-width") > 0) {
      const auto w = common::parse_double(half_width_);
      if (!w || !(*w > 0.0 && *w < 1e6))
        return fail("--channel-half-width: " + half_width_ +
                    " is not allowed; allowed: a number of micrometres in (0, 1e6)");
      width = *w;
    }
    try {
      in.contour = read_contour(contour_, width);
    } catch (const std::exception& e) {
      return fail("--contour: " + std::string(e.what()) +
                  " is not allowed; allowed: a CSV with columns z and y and at least " +
                  std::to_string(kMinContourPoints) + " finite points");
    }
    const double unit = width > 0.0 ? width : 1.0;  // the contour's unit in ell
    in.contour->error = ae::kLength;
    if (app->count("--contour-error") > 0) {
      const auto e = common::parse_double(contour_error_);
      if (!e || !(*e > 0.0 && *e < 0.5 * unit))
        return fail("--contour-error: " + contour_error_ +
                    " is not allowed; allowed: a number in (0, " + exact_number(0.5 * unit) +
                    "), the contour's unit");
      in.contour->error = *e / unit;
    } else {
      assumed_.push_back({"--contour-error", ae::kLength * unit});
    }
    return 0;
  }

  // The measured values and errors of the options into in, with their combinations
  // checked; 0, or the exit status of the refusal.
  int read_measurements(InferInput& in) {
    auto fail = [](const std::string& m) { return input_error("infer", m); };
    Measured* slots[] = {&in.metric[kLength],
                         &in.metric[kApparentSize],
                         &in.metric[kAxialLength],
                         &in.metric[kVelocityRatio],
                         &in.velocity,
                         &in.viscosity,
                         &in.mean_velocity};
    for (std::size_t i = 0; i < q_.size(); ++i) {
      const Quantity& q = q_[i];
      const std::string flag = q.flag;
      if (app->count(flag) > 0) {
        const auto v = common::parse_double(q.value);
        if (!v || *v <= q.lo || *v >= q.hi)
          return fail(flag + ": " + q.value + " is not allowed; allowed: a number in (" +
                      exact_number(q.lo) + ", " + exact_number(q.hi) + ")");
        slots[i]->value = *v;
      }
      if (app->count(flag + "-error") > 0) {
        const auto e = common::parse_double(q.error);
        if (app->count(flag) == 0)
          return fail(flag + "-error: given without " + flag + " is not allowed; allowed: with " +
                      flag);
        if (!e || *e < 0.0 || *e >= slots[i]->value)
          return fail(flag + "-error: " + q.error + " is not allowed; allowed: a number in [0, " +
                      q.value + ")");
        slots[i]->error = *e;
      } else if (app->count(flag) > 0 && q.assumed_error > 0.0) {
        slots[i]->error = q.relative ? q.assumed_error * slots[i]->value : q.assumed_error;
        assumed_.push_back({flag + "-error", slots[i]->error});
      }
    }
    if (!in.contour && (!in.metric[kLength].given() || !in.metric[kApparentSize].given()))
      return input_error("infer",
                         std::string(in.metric[kLength].given() ? "--apparent-size" : "--length") +
                             ": none is not allowed; allowed: a measured value (L / ell and "
                             "a_app / ell are both needed)");
    if (in.mean_velocity.given() && in.metric[kVelocityRatio].given())
      return input_error("infer",
                         "--velocity-ratio: given with --mean-velocity is not allowed; "
                         "allowed: one of them (the ratio is v_O / V)");
    if (in.mean_velocity.given() && !in.velocity.given())
      return input_error("infer",
                         "--mean-velocity: without --velocity is not allowed; allowed: "
                         "with --velocity (v_O / V is the measured ratio)");
    if ((in.velocity.given() || in.mean_velocity.given()) != in.viscosity.given())
      return input_error("infer",
                         std::string(in.viscosity.given() ? "--viscosity" : "--velocity") +
                             ": alone is not allowed; allowed: --velocity with --viscosity "
                             "(G_s = mu v_O / ((v_O / V) Ca))");
    if (in.mean_velocity.given()) {
      // The measured v_O / V is one more constraint on (a/ell, Ca).
      Measured& r = in.metric[kVelocityRatio];
      r.value = in.velocity.value / in.mean_velocity.value;
      r.error = r.value * std::hypot(in.velocity.error / in.velocity.value,
                                     in.mean_velocity.error / in.mean_velocity.value);
      // The derived ratio obeys --velocity-ratio's own range (a capsule in a pore moves at
      // less than three times the mean flow).
      const Quantity& ratio = q_[kVelocityRatio];
      if (!(r.value > ratio.lo && r.value < ratio.hi))
        return fail("--velocity / --mean-velocity: " + exact_number(r.value) +
                    " is not allowed; allowed: a ratio v_O / V in (" + exact_number(ratio.lo) +
                    ", " + exact_number(ratio.hi) + "), as --velocity-ratio");
    }
    if (in.metric[kAxialLength].given() && in.metric[kLength].given() &&
        in.metric[kAxialLength].value > in.metric[kLength].value)
      return fail("--axial-length: " + q_[kAxialLength].value +
                  " is not allowed; allowed: at most --length (" + q_[kLength].value +
                  "): L_a is measured on the axis, within L");
    return 0;
  }

  // A value, its error and, where infer gives them, its 68 % and 95 % intervals.
  static nlohmann::json quantity(double value, double error, const std::array<double, 4>& iv) {
    nlohmann::json q = {{"value", value}, {"error", error}};
    if (std::isfinite(iv[0])) q["interval_68"] = {iv[0], iv[1]}, q["interval_95"] = {iv[2], iv[3]};
    return q;
  }
  static std::string intervals(const std::array<double, 4>& iv) {
    if (!std::isfinite(iv[0])) return "";
    char b[96];
    std::snprintf(b, sizeof b, "   (68 %%: %.4g to %.4g; 95 %%: %.4g to %.4g)", iv[0], iv[1], iv[2],
                  iv[3]);
    return b;
  }

  // The answer as printed by --json and written by --plot.
  nlohmann::json answer(const InferResult& r, const InferInput& in) const {
    {
      nlohmann::json j = {{"status", r.status},
                          {"message", r.message},
                          {"pore", pore_},
                          {"model", r.model},
                          {"evaluations", r.evaluations}};
      nlohmann::json assumed = nlohmann::json::object();
      for (const auto& [flag, e] : assumed_) assumed[flag] = e;
      j["assumed_errors"] = assumed;
      if (r.status == "ok") {
        j["size_ratio"] = quantity(r.a, r.a_error, r.a_interval);
        j["ca"] = quantity(r.ca, r.ca_error, r.ca_interval);
        j["velocity_ratio"] = {{"value", r.velocity_ratio}, {"error", r.velocity_ratio_error}};
        if (r.shear_modulus == r.shear_modulus) {
          j["shear_modulus"] =
              quantity(r.shear_modulus, r.shear_modulus_error, r.shear_modulus_interval);
          j["shear_modulus"]["unit"] = "N/m";
        }
        j["interval_method"] = r.interval_method;
        j["other_solutions"] = nlohmann::json::array();
        for (const auto& o : r.other_solutions)
          j["other_solutions"].push_back({{"size_ratio", o[0]}, {"ca", o[1]}, {"misfit", o[2]}});
        j["misfit"] = r.misfit;
        j["fitted"] = {{"length", r.fitted[kLength]},
                       {"apparent_size_ratio", r.fitted[kApparentSize]},
                       {"axial_length", r.fitted[kAxialLength]},
                       {"velocity_ratio", r.fitted[kVelocityRatio]}};
        if (in.contour)
          j["contour"] = {{"points", in.contour->size()},
                          {"error", in.contour->error},
                          {"rms_distance", r.contour_rms},
                          {"centre_z", r.contour_shift}};
      }
      return j;
    }
  }

  // The answer's files and figures in the --plot folder: infer.json, posterior.csv, chart.csv,
  // answer.csv, and with a contour contour.csv and profile.csv (data/gnuplot/infer_*.gp).
  bool write_plot(const InferResult& r, const InferInput& in, const DatabaseModel& db) const {
    namespace fs = std::filesystem;
    const fs::path dir = plot_;
    fs::create_directories(dir);
    common::write_text_atomic(dir / "infer.json", dump(answer(r, in)) + "\n");
    std::string post = "size_ratio,ca,delta_chi2\n", chart = "size_ratio,ca\n";
    for (const auto& q : r.posterior_grid)
      post += exact_number(q[0]) + ',' + exact_number(q[1]) + ',' + exact_number(q[2]) + '\n';
    for (const auto& q : db.grid_points())
      chart += exact_number(q[0]) + ',' + exact_number(q[1]) + '\n';
    std::string ans =
        "size_ratio,ca,other\n" + exact_number(r.a) + ',' + exact_number(r.ca) + ",0\n";
    for (const auto& o : r.other_solutions)
      ans += exact_number(o[0]) + ',' + exact_number(o[1]) + ",1\n";
    common::write_text_atomic(dir / "posterior.csv", post);
    common::write_text_atomic(dir / "chart.csv", chart);
    common::write_text_atomic(dir / "answer.csv", ans);
    char title[160];
    std::snprintf(title, sizeof title, "a/ell = %.4f, Ca = %.4f; %s", r.a, r.ca,
                  r.interval_method.c_str());
    std::vector<Figure> figures = {{"infer_region", {{"TITLE", title}}}};
    if (in.contour && !r.fitted_profile.empty()) {
      const ProfileCurve c = profile_curve(r.fitted_profile);
      std::string prof = "y,z\n", pts = "y,z\n";
      for (std::size_t k = 0; k < c.y.size(); ++k)
        prof += exact_number(c.y[k]) + ',' + exact_number(c.z[k]) + '\n';
      for (std::size_t k = c.y.size(); k-- > 0;)
        prof += exact_number(-c.y[k]) + ',' + exact_number(c.z[k]) + '\n';
      for (std::size_t j = 0; j < in.contour->size(); ++j)
        pts += exact_number(in.contour->y[j]) + ',' +
               exact_number(in.contour->z[j] - r.contour_shift) + '\n';
      common::write_text_atomic(dir / "profile.csv", prof);
      common::write_text_atomic(dir / "contour.csv", pts);
      std::snprintf(title, sizeof title,
                    "%zu measured points, %.4f ell RMS from the fitted profile", in.contour->size(),
                    r.contour_rms);
      figures.push_back({"infer_contour", {{"TITLE", title}}});
    }
    const bool drawn = render_figures(dir, "figures.gp",
                                      "# written by capsule infer --plot; redraw with `gnuplot "
                                      "figures.gp`",
                                      figures, kProfileCanvas);
    std::fprintf(stderr, "%s %s\n", drawn ? "figures:" : "figures failed (gnuplot):",
                 (dir / "infer_region.{png,pdf}").string().c_str());
    return drawn;
  }

  static std::string dump(const nlohmann::json& j) {
    // A path that is not UTF-8 (a byte-named file) is printed with U+FFFD, not dropped.
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  }

  void print(const InferResult& r, const InferInput& in) const {
    if (json_) {
      std::printf("%s\n", dump(answer(r, in)).c_str());
      return;
    }
    std::printf("model: %s (%d evaluations)\n", r.model.c_str(), r.evaluations);
    if (!assumed_.empty()) {
      std::string line;
      for (const auto& [flag, e] : assumed_) {
        char b[80];
        std::snprintf(b, sizeof b, "%s %.3g", flag.c_str(), e);
        line += (line.empty() ? "" : ", ") + std::string(b);
      }
      std::printf(
          "assumed errors (none given: a pixel, 0.02 ell, for L, L_a and contour points, half "
          "one for a_app, 1 %% for velocities): %s\n",
          line.c_str());
    }
    if (r.status != "ok") {
      std::printf("no answer (%s): %s\n", r.status.c_str(), r.message.c_str());
      return;
    }
    const bool posterior = r.interval_method == "posterior";
    std::printf("a/ell   = %.4f +- %.4f%s\nCa      = %.4f +- %.4f%s\n", r.a, r.a_error,
                intervals(r.a_interval).c_str(), r.ca, r.ca_error,
                intervals(r.ca_interval).c_str());
    std::printf("v_O / V = %.4f +- %.4f\n", r.velocity_ratio, r.velocity_ratio_error);
    if (r.shear_modulus == r.shear_modulus)
      std::printf("G_s     = %.4f +- %.4f N/m%s\n", r.shear_modulus, r.shear_modulus_error,
                  intervals(r.shear_modulus_interval).c_str());
    if (in.contour)
      std::printf(
          "contour: %zu points, %.4f ell RMS from the fitted profile, its centre of mass "
          "at z = %.4f ell\n",
          in.contour->size(), r.contour_rms, r.contour_shift);
    for (const auto& o : r.other_solutions)
      std::printf(
          "another solution fits as well: a/ell = %.4f, Ca = %.4f (%.2f standard errors, "
          "RMS)\n",
          o[0], o[1], o[2]);
    std::printf("(%s, from the measurement errors%s; %s)\n",
                posterior ? "the best fit; +- half its 68 % interval, and the intervals of the "
                            "posterior over the database"
                          : "+- one standard uncertainty",
                pore_ == "square" ? " and the database's interpolation error" : "",
                r.message.c_str());
  }

  std::string pore_ = "square", database_, mesh_ = "3", contour_, contour_error_, half_width_,
              plot_, laws_;
  inline static const OutKind kPlotKind{"an infer --plot folder", {"infer.json"}, {}};
  bool json_ = false;
  std::vector<std::pair<std::string, double>> assumed_;  // error options filled in
  std::vector<Quantity> q_ = {
      {"--length", "measured capsule length L / ell", 0.0, 10.0, ae::kLength, false, "", ""},
      {"--apparent-size", "apparent size a_app / ell (the yz profile revolved about the axis)", 0.0,
       1.5, ae::kApparentSize, false, "", ""},
      {"--axial-length", "measured axial length L_a / ell (on the axis)", 0.0, 10.0, ae::kLength,
       false, "", ""},
      {"--velocity-ratio", "measured v_O / V (capsule over mean flow velocity)", 0.0, 3.0,
       ae::kRelative, true, "", ""},
      {"--velocity", "capsule velocity v_O, m/s", 0.0, 100.0, ae::kRelative, true, "", ""},
      {"--viscosity", "suspending-fluid viscosity mu, Pa s", 0.0, 1e4, 0.0, false, "", ""},
      {"--mean-velocity", "mean flow velocity V in the pore, m/s", 0.0, 100.0, ae::kRelative, true,
       "", ""}};
};

}  // namespace

std::unique_ptr<Subcommand> add_infer(CLI::App& parent) {
  return std::make_unique<InferCommand>(parent);
}

}  // namespace capsule::compare
