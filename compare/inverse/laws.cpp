#include "compare/inverse/laws.hpp"

#include <cmath>
#include <cstdio>

namespace capsule::compare {

LawComparison compare_laws(const std::vector<ForwardModel*>& models,
                           const std::vector<std::string>& laws, const InferInput& in) {
  LawComparison c;
  for (std::size_t k = 0; k < models.size(); ++k) {
    c.fits.push_back({laws[k], infer(*models[k], in)});
    const InferResult& r = c.fits.back().result;
    // A law that cannot meet the measurements at all (no_solution) still has an evidence:
    // it loses by it. One without a posterior (outside the database) does not compete.
    if (!std::isfinite(r.log_evidence)) continue;
    if (c.best < 0 || r.log_evidence > c.fits[c.best].result.log_evidence) c.best = int(k);
  }
  if (c.best < 0) {
    c.verdict = "no database gives a posterior for these measurements";
    return c;
  }
  int next = -1;
  for (std::size_t k = 0; k < c.fits.size(); ++k)
    if (int(k) != c.best && std::isfinite(c.fits[k].result.log_evidence) &&
        (next < 0 || c.fits[k].result.log_evidence > c.fits[next].result.log_evidence))
      next = int(k);
  const LawFit& b = c.fits[c.best];
  char v[300];
  if (next < 0) {
    std::snprintf(v, sizeof v, "only %s gives a posterior for these measurements", b.law.c_str());
    c.verdict = v;
    return c;
  }
  const LawFit& n = c.fits[next];
  c.log_bayes = b.result.log_evidence - n.result.log_evidence;
  c.log_likelihood = 0.5 * (n.result.chi2 - b.result.chi2);
  c.distinguishable = c.log_bayes >= kDistinguishable;
  if (c.distinguishable)
    std::snprintf(v, sizeof v,
                  "%s fits better than %s: ln Bayes factor %.2f (evidence ratio %.3g), likelihood "
                  "ratio at the best fits %.3g",
                  b.law.c_str(), n.law.c_str(), c.log_bayes, std::exp(c.log_bayes),
                  std::exp(c.log_likelihood));
  else
    std::snprintf(v, sizeof v,
                  "the measurements do not tell %s from %s: ln Bayes factor %.2f (below %.0f), "
                  "likelihood ratio at the best fits %.3g",
                  b.law.c_str(), n.law.c_str(), c.log_bayes, kDistinguishable,
                  std::exp(c.log_likelihood));
  c.verdict = v;
  return c;
}

}  // namespace capsule::compare
