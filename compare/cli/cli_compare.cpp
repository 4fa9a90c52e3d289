// capsule compare: both models on one circular-pore scene (comparison.json, figures 5-6),
// a chart of both over a Ca list (--chart), the Ca_max table (--camax), the 3D model in both
// pores (--pores), or two sweep databases, square and circle (--databases).
//
// Sample runs:
//   capsule compare --out runs/reference
//   capsule compare --chart --size-ratio 0.9 --ca 0.01,0.02,0.03 --jobs 2 --out runs/chart
//   capsule compare --camax --size-ratios 0.8,0.9 --levels 1,2 --out runs/camax-table
//   capsule compare --databases data/square_pore,data/circle_pore --size-ratio 0.9

#include <algorithm>

#include "compare/camax/camax.hpp"
#include "compare/cli/cli.hpp"
#include "compare/inverse/databases.hpp"
#include "compare/pairing/pairing.hpp"

namespace capsule::compare {

namespace {

namespace fs = std::filesystem;

class CompareCommand final : public Subcommand {
 public:
  CompareCommand(CLI::App& parent, std::string program) : program_(std::move(program)) {
    app = parent.add_subcommand(
        "compare", "run the axisymmetric and 3D models on one circular-pore scene and compare");
    raw_.values["mesh"] = "2", raw_.values["threads"] = "2", raw_.values["model"] = "3d";
    add_scene_options(
        app, raw_, {"size_ratio", "ca", "mesh", "law", "skalak_c", "membrane", "t_end", "threads"});
    app->add_flag("--chart", chart_,
                  "chart both models over a comma-separated --ca list (one process per case)");
    app->add_option("--jobs", jobs_, "--chart: cases run at once, 1..64")
        ->capture_default_str()
        ->type_name("INTEGER");
    app->add_option("--pores", pores_,
                    "circle,square: the 3D model in both pores at the same a/ell and Ca (the "
                    "paper's figures 7-10): pores.json and pores.{png,pdf}")
        ->type_name("LIST");
    app->add_option("--databases", databases_,
                    "SQUARE,CIRCLE: two sweep databases (database.csv or its folder): the "
                    "paper's figures 11 (at --size-ratio) and 12 and its statements of "
                    "sections 4.1-4.3 against our numbers")
        ->type_name("LIST");
    app->add_flag("--camax", camax_,
                  "Ca_max of both models over --size-ratios (axisym level 3, 3D at each of "
                  "--levels): camax.csv and camax.{png,pdf}; resumes from OUT");
    app->add_option("--size-ratios", ratios_, "--camax: a/R list, each in (0, 1.5]")
        ->capture_default_str()
        ->type_name("LIST");
    app->add_option("--levels", levels_, "--camax: 3D mesh levels, a list of 1..5")
        ->capture_default_str()
        ->type_name("LIST");
    app->add_option("--tol", tol_, "--camax: relative width of the 3D brackets, in (0, 0.5)")
        ->capture_default_str()
        ->type_name("NUMBER");
  }

  int execute() override {
    if (camax_ && chart_)
      return input_error("compare",
                         "--chart: given with --camax is not allowed; allowed: one of --chart, "
                         "--camax, or neither");
    if (app->count("--pores") > 0 && (camax_ || chart_))
      return input_error("compare",
                         "--pores: given with --chart or --camax is not allowed; "
                         "allowed: one of --pores, --chart, --camax");
    const int modes = int(camax_) + int(chart_) + int(app->count("--pores") > 0) +
                      int(app->count("--databases") > 0);
    if (modes > 1)
      return input_error("compare",
                         "--databases: given with --pores, --chart or --camax is not allowed; "
                         "allowed: one of --databases, --pores, --chart, --camax");
    if (app->count("--databases") > 0) return databases();
    if (app->count("--pores") > 0) return pores();
    if (camax_) return camax_table();
    if (chart_) return chart();
    if (const std::string e =
            unused_option(*app,
                          {"--size-ratio", "--ca", "--mesh", "--law", "--skalak-c", "--membrane",
                           "--t-end", "--threads", "--out", "--quiet"},
                          "plain compare");
        !e.empty())
      return input_error("compare", e);
    common::Scene s;
    if (const auto err = to_scene(raw_, s)) return input_error("compare", err->message());
    fs::path out;
    if (const std::string e = choose_out(*app, s.out, default_out("compare", s), out,
                                         {"a compare folder", {"comparison.json"}, {}});
        !e.empty())
      return input_error("compare", e);
    return exit_status([&] { return compare_command(s, out); });
  }

 private:
  int camax_table() {
    // 3D probes run one thread each, at --levels; --size-ratios replaces --size-ratio.
    if (const std::string e =
            unused_option(*app,
                          {"--camax", "--size-ratios", "--levels", "--tol", "--ca", "--law",
                           "--skalak-c", "--membrane", "--t-end", "--out", "--quiet"},
                          "compare --camax");
        !e.empty())
      return input_error("compare", e);
    common::Scene s;
    if (const auto err = to_scene(raw_, s)) return input_error("compare", err->message());
    std::vector<double> rs;
    if (const std::string e =
            scene_list(raw_, "size_ratio", "--size-ratios", ratios_, "(0, 1.5]", rs);
        !e.empty())
      return input_error("compare", e);
    s.size_ratio = rs.back();
    std::vector<int> ls;
    const auto level_items = strict_list(levels_);
    for (const std::string& item : level_items ? *level_items : std::vector<std::string>{""}) {
      const auto l = common::parse_int(item);
      if (!l || *l < 1 || *l > 5 || std::find(ls.begin(), ls.end(), *l) != ls.end())
        return input_error("compare", "--levels: \"" + levels_ +
                                          "\" is not allowed; allowed: a list of distinct "
                                          "levels 1..5");
      ls.push_back(*l);
    }
    const auto t = common::parse_double(tol_);
    if (!t || *t <= 0.0 || *t >= 0.5)
      return input_error("compare",
                         "--tol: " + tol_ + " is not allowed; allowed: a number in (0, 0.5)");
    fs::path out;
    if (const std::string e = choose_out(*app, s.out, default_out("camax-table", s), out,
                                         {"a Ca_max table folder", {"camax.csv"}, {}});
        !e.empty())
      return input_error("compare", e);
    return exit_status([&] { return camax_table_command(s, rs, ls, *t, out); });
  }

  int pores() {
    if (const std::string e =
            unused_option(*app,
                          {"--pores", "--size-ratio", "--ca", "--mesh", "--law", "--skalak-c",
                           "--membrane", "--t-end", "--threads", "--out", "--quiet"},
                          "compare --pores");
        !e.empty())
      return input_error("compare", e);
    if (pores_ != "circle,square")
      return input_error("compare",
                         "--pores: " + pores_ + " is not allowed; allowed: circle,square");
    common::Scene s;
    if (const auto err = to_scene(raw_, s)) return input_error("compare", err->message());
    fs::path out;
    if (const std::string e = choose_out(*app, s.out, default_out("pores", s), out,
                                         {"a compare --pores folder", {"pores.json"}, {}});
        !e.empty())
      return input_error("compare", e);
    return exit_status([&] { return pores_command(s, out); });
  }

  int databases() {
    if (const std::string e = unused_option(
            *app, {"--databases", "--size-ratio", "--out", "--quiet"}, "compare --databases");
        !e.empty())
      return input_error("compare", e);
    const auto items = strict_list(databases_);
    if (!items || items->size() != 2)
      return input_error("compare", "--databases: " + databases_ +
                                        " is not allowed; allowed: two database files or "
                                        "folders, square then circle");
    std::vector<fs::path> files;
    for (const std::string& item : *items) {
      const fs::path p = fs::is_directory(item) ? fs::path(item) / "database.csv" : fs::path(item);
      if (!fs::is_regular_file(p))
        return input_error("compare", "--databases: " + item +
                                          " is not allowed; allowed: a database.csv or a "
                                          "folder holding one");
      files.push_back(p);
    }
    common::Scene s;
    if (const auto err = to_scene(raw_, s)) return input_error("compare", err->message());
    fs::path out;
    if (const std::string e = choose_out(*app, s.out, default_out("databases", s), out,
                                         {"a compare --databases folder", {"databases.json"}, {}});
        !e.empty())
      return input_error("compare", e);
    return exit_status([&] { return databases_command(files[0], files[1], s.size_ratio, out); });
  }

  int chart() {
    // Each case runs one thread (--jobs of them at once).
    if (const std::string e =
            unused_option(*app,
                          {"--chart", "--jobs", "--size-ratio", "--ca", "--mesh", "--law",
                           "--skalak-c", "--membrane", "--t-end", "--out", "--quiet"},
                          "compare --chart");
        !e.empty())
      return input_error("compare", e);
    // Each Ca of the list validated as a scene of its own.
    std::vector<double> cas;
    if (const std::string e = scene_list(raw_, "ca", "--ca", raw_.values.at("ca"), "(0, 10]", cas);
        !e.empty())
      return input_error("compare", e);
    RawScene last = raw_;  // the base scene: the other options, with the list's last Ca
    last.values["ca"] = exact_number(cas.back());
    common::Scene s;
    if (const auto err = to_scene(last, s)) return input_error("compare", err->message());
    const auto j = common::parse_int(jobs_);
    if (!j || *j < 1 || *j > 64)
      return input_error("compare",
                         "--jobs: " + jobs_ + " is not allowed; allowed: an integer in 1..64");
    fs::path out;
    if (const std::string e = choose_out(*app, s.out, default_out("chart", s), out,
                                         {"a chart folder", {"chart.csv"}, {}});
        !e.empty())
      return input_error("compare", e);
    return exit_status([&] { return chart_command(program_, s, cas, *j, out); });
  }

  std::string program_;
  RawScene raw_;
  bool chart_ = false, camax_ = false;
  std::string pores_, databases_;
  std::string jobs_ = "2", ratios_ = "0.8,0.9,1.0,1.1", levels_ = "1,2", tol_ = "0.05";
};

}  // namespace

std::unique_ptr<Subcommand> add_compare(CLI::App& parent, const std::string& program) {
  return std::make_unique<CompareCommand>(parent, program);
}

}  // namespace capsule::compare
