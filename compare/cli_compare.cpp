// capsule compare: both models on one circular-pore scene (comparison.json, figures 5-6),
// a chart of both over a Ca list (--chart), or the Ca_max table (--camax).
//
// Sample runs:
//   capsule compare --out runs/reference
//   capsule compare --chart --size-ratio 0.9 --ca 0.01,0.02,0.03 --jobs 2 --out runs/chart
//   capsule compare --camax --size-ratios 0.8,0.9 --levels 1,2 --out runs/camax-table

#include "compare/cli.hpp"
#include "compare/commands.hpp"

namespace capsule::compare {

namespace {

namespace fs = std::filesystem;

class CompareCommand final : public Subcommand {
 public:
  CompareCommand(CLI::App& parent, std::string program) : program_(std::move(program)) {
    app = parent.add_subcommand(
        "compare", "run the axisymmetric and 3D models on one circular-pore scene and compare");
    raw_.values["mesh"] = "2", raw_.values["threads"] = "2", raw_.values["model"] = "3d";
    add_scene_options(app, raw_,
                      {"size_ratio", "ca", "mesh", "law", "skalak_c", "t_end", "threads"});
    app->add_flag("--chart", chart_,
                  "chart both models over a comma-separated --ca list (one process per case)");
    app->add_option("--jobs", jobs_, "--chart: cases run at once, 1..64")->capture_default_str();
    app->add_flag("--camax", camax_,
                  "Ca_max of both models over --size-ratios (axisym level 3, 3D at each of "
                  "--levels): camax.csv and camax.{png,pdf}; resumes from OUT");
    app->add_option("--size-ratios", ratios_, "--camax: a/R list")->capture_default_str();
    app->add_option("--levels", levels_, "--camax: 3D mesh levels 1..5")->capture_default_str();
    app->add_option("--tol", tol_, "--camax: relative width of the 3D brackets, in (0, 0.5)")
        ->capture_default_str();
  }

  int execute() override {
    if (camax_) return camax_table();
    if (chart_) return chart();
    common::Scene s;
    if (const auto err = to_scene(raw_, s)) return input_error("compare", err->message());
    const fs::path out = s.out.empty() ? default_out("compare", s) : fs::path(s.out);
    if (const std::string e = out_problem(out); !e.empty()) return input_error("compare", e);
    return compare_command(s, out);
  }

 private:
  int camax_table() {
    common::Scene s;
    std::vector<double> rs;
    for (const std::string& item : split_list(ratios_)) {
      RawScene one = raw_;
      one.values["size_ratio"] = item;
      // The scene check names --size-ratio; the option given was --size-ratios.
      if (auto err = to_scene(one, s)) {
        err->parameter = "--size-ratios";
        return input_error("compare", err->message());
      }
      rs.push_back(s.size_ratio);
    }
    std::vector<int> ls;
    for (const std::string& item : split_list(levels_)) {
      const auto l = common::parse_int(item);
      if (!l || *l < 1 || *l > 5)
        return input_error("compare",
                           "--levels: " + levels_ + " is not allowed; allowed: a list of 1..5");
      ls.push_back(*l);
    }
    const auto t = common::parse_double(tol_);
    if (!t || *t <= 0.0 || *t >= 0.5)
      return input_error("compare",
                         "--tol: " + tol_ + " is not allowed; allowed: a number in (0, 0.5)");
    if (rs.empty())
      return input_error("compare", "--size-ratios: empty is not allowed; allowed: a list a,b,c");
    const fs::path out = s.out.empty() ? default_out("camax-table", s) : fs::path(s.out);
    if (const std::string e = out_problem(out); !e.empty()) return input_error("compare", e);
    return camax_table_command(s, rs, ls, *t, out);
  }

  int chart() {
    // Each Ca of the list validated as a scene of its own.
    std::vector<double> cas;
    common::Scene s;
    for (const std::string& item : split_list(raw_.values.at("ca"))) {
      RawScene one = raw_;
      one.values["ca"] = item;
      if (const auto err = to_scene(one, s)) return input_error("compare", err->message());
      cas.push_back(s.ca);
    }
    const auto j = common::parse_int(jobs_);
    if (!j || *j < 1 || *j > 64)
      return input_error("compare",
                         "--jobs: " + jobs_ + " is not allowed; allowed: an integer in 1..64");
    if (cas.empty())
      return input_error("compare", "--ca: empty is not allowed; allowed: a list a,b,c");
    const fs::path out = s.out.empty() ? default_out("chart", s) : fs::path(s.out);
    if (const std::string e = out_problem(out); !e.empty()) return input_error("compare", e);
    return chart_command(program_, s, cas, *j, out);
  }

  std::string program_;
  RawScene raw_;
  bool chart_ = false, camax_ = false;
  std::string jobs_ = "2", ratios_ = "0.8,0.9,1.0,1.1", levels_ = "1,2", tol_ = "0.05";
};

}  // namespace

std::unique_ptr<Subcommand> add_compare(CLI::App& parent, const std::string& program) {
  return std::make_unique<CompareCommand>(parent, program);
}

}  // namespace capsule::compare
