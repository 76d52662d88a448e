// animation/spec_problem.h: what a spec's validate() reports — each rule the spec breaks, located.
//
//   for (const animation::SpecProblem& p : spec.validate()) std::printf("%s: %s\n", p.where.c_str(), p.what.c_str());
//
// `where` is a JSON pointer relative to the spec ("/duration", "/key_times/2", "" for the spec
// itself), so scenes/ names the shot file's place by prefixing the spec's own pointer; `what`
// says what was expected. The specs' validate() functions list the rules once, in their
// headers; the runtime objects built from a spec assume it is valid (and clamp what is not, so
// that evaluation never gives NaN).
#pragma once

#include <string>
#include <vector>

namespace animation {

struct SpecProblem {
  std::string where;
  std::string what;
};

using SpecProblems = std::vector<SpecProblem>;

}  // namespace animation
