// `lumiflow list --solvers --params`: every solver's parameters as its code reads them (a
// documenting ParamReader through the solver's validate(), see core/param_docs.h), as text
// or as the Markdown of docs/parameters.md.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "core/param_docs.h"
#include "harness/solver.h"

namespace lumiflow {

struct SolverParamDocs {
  const harness::SolverInfo* solver = nullptr;
  std::vector<DocumentedParam> params;
  std::vector<std::string> problems;  // undocumented keys, stale entries, a read that failed
};

SolverParamDocs document_solver(const harness::SolverInfo& solver);

// Writes the listing; returns the number of problems (each also written to `errors`).
int write_param_docs(const std::vector<const harness::SolverInfo*>& solvers, bool markdown, std::ostream& out,
                     std::ostream& errors);

}  // namespace lumiflow
