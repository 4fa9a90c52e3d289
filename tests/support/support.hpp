#pragma once
// Helpers the tests share: run the capsule program, read a file whole, read a CSV table
// by column name (the program's tables and the reference tables of data/).

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace capsule::testing {

/// Exit status of `capsule ARGS` (stdout and stderr discarded); 128 + N for signal N.
inline int capsule_status(const std::string& args) {
  const std::string cmd = std::string(CAPSULE_BINARY) + " " + args + " >/dev/null 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

/// Exit status of the fault-injecting harness `faulty_capsule FAULT ARGS` (FAULT:
/// checkpoints=N or renames=N, tests/support/faulty_capsule.cpp); 137 when it killed itself.
inline int faulty_status(const std::string& fault, const std::string& args) {
  const std::string cmd =
      std::string(CAPSULE_FAULTY_BINARY) + " " + fault + " " + args + " >/dev/null 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

/// A fresh path under the temporary folder, unique to this test process: TMP/<prefix>_<name>_<pid>
/// (removed first if a crashed run left it).
inline std::filesystem::path scratch_path(const std::string& prefix, const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  (prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A CSV table: leading `#` lines are comments (in data/ the first one names the source),
/// then a header line, then one row per line. Cells stay text until a test asks for a
/// number, so a table may carry a text column (a publication, a pore shape).
class CsvTable {
 public:
  explicit CsvTable(const std::filesystem::path& csv) : path_(csv.string()) {
    std::ifstream in(csv);
    if (!in) throw std::runtime_error("cannot read " + path_);
    std::string line;
    while (std::getline(in, line) && !line.empty() && line[0] == '#') comments_.push_back(line);
    header_ = split(line);
    while (std::getline(in, line))
      if (!line.empty()) rows_.push_back(split(line));
  }

  const std::vector<std::string>& comments() const { return comments_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return rows_.size(); }
  /// Cells in row `row` (for a check of the table's shape).
  std::size_t cells(std::size_t row) const { return rows_.at(row).size(); }

  const std::string& text(const std::string& column, std::size_t row) const {
    return rows_.at(row).at(index(column));
  }
  double number(const std::string& column, std::size_t row) const {
    return std::stod(text(column, row));
  }
  std::vector<double> column(const std::string& name) const {
    std::vector<double> c;
    for (std::size_t i = 0; i < rows(); ++i) c.push_back(number(name, i));
    return c;
  }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  }
  std::size_t index(const std::string& column) const {
    for (std::size_t k = 0; k < header_.size(); ++k)
      if (header_[k] == column) return k;
    throw std::runtime_error(path_ + ": no column " + column);
  }

  std::string path_;
  std::vector<std::string> comments_, header_;
  std::vector<std::vector<std::string>> rows_;
};

/// The reference-data folder data/ of the source tree (its README lists the files).
inline std::filesystem::path data_dir() {
  return CAPSULE_DATA_DIR;
}

/// A reference table of data/ by file name, e.g. "haberman_sayre.csv".
inline CsvTable read_reference_table(const std::string& name) {
  return CsvTable(data_dir() / name);
}

}  // namespace capsule::testing
