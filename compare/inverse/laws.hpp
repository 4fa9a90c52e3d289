#pragma once
// Which membrane law fits a measured capsule better (issue 30 item 4, the paper's
// "discriminating power"): the same measurements fitted against databases made with different
// laws (neo-Hookean, Skalak, ...), each with its own posterior (posterior.hpp). The evidence
// ratio (Bayes factor) B = Z_1 / Z_2 of the flat priors over each database's charted domain
// weighs the whole fit; the likelihood ratio at the best fits, exp((chi^2_2 - chi^2_1) / 2),
// the best points only. |ln B| >= kDistinguishable (B or 1/B above 20: "strong" on Kass &
// Raftery's scale, J. Am. Stat. Assoc. 90, 1995) names a law; below it the measurements do not
// tell the laws apart, and infer says so.

#include <string>
#include <vector>

#include "compare/inverse/infer.hpp"

namespace capsule::compare {

inline constexpr double kDistinguishable = 3.0;

struct LawFit {
  std::string law;  // the database's law column, or its file name
  InferResult result;
};

struct LawComparison {
  std::vector<LawFit> fits;
  int best = -1;                // the fit of the largest evidence among those answered
  double log_bayes = NAN;       // ln(Z_best / Z_next)
  double log_likelihood = NAN;  // (chi^2_next - chi^2_best) / 2
  bool distinguishable = false;
  std::string verdict;  // for people
};

/// The measurements `in` against each model (one per law; `laws` their names).
LawComparison compare_laws(const std::vector<ForwardModel*>& models,
                           const std::vector<std::string>& laws, const InferInput& in);

}  // namespace capsule::compare
