#include "app/param_listing.h"

#include <fmt/format.h>

#include <exception>

namespace lumiflow {

SolverParamDocs document_solver(const harness::SolverInfo& solver) {
  SolverParamDocs out;
  out.solver = &solver;
  ParamDocRecorder docs;
  try {
    ParamReader r = ParamReader::for_documentation(docs);
    solver.validate(r);
  } catch (const std::exception& e) {
    // A read() that cannot run on its defaults (it loads a file without asking documenting()).
    out.problems.push_back(std::string("its parameters could not be read with their defaults: ") + e.what());
  }
  out.params = docs.params();
  for (std::string& p : docs.problems()) out.problems.push_back(std::move(p));
  return out;
}

namespace {

std::string allowed(const DocumentedParam& p) {
  std::string s;
  for (const std::string& c : p.constraints) s += (s.empty() ? "" : "; ") + c;
  return s;
}

std::string default_of(const DocumentedParam& p) { return p.required ? "required" : p.default_value; }

// A Markdown table cell: no line breaks, pipes escaped.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

void write_markdown(const SolverParamDocs& d, std::ostream& out) {
  const harness::SolverInfo& s = *d.solver;
  out << fmt::format("\n## `{}` ({}, version {})\n\n{}\n\n", s.name, s.family, s.version, s.summary);
  out << "| key | type | default | unit | allowed | description |\n|---|---|---|---|---|---|\n";
  for (const DocumentedParam& p : d.params)
    out << fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", p.key, p.type, cell(default_of(p)), cell(p.unit),
                       cell(allowed(p)), cell(p.text));
}

void write_text(const SolverParamDocs& d, std::ostream& out) {
  const harness::SolverInfo& s = *d.solver;
  out << fmt::format("{} ({}, v{}): {}\n", s.name, s.family, s.version, s.summary);
  for (const DocumentedParam& p : d.params) {
    std::string line = fmt::format("  {:<24} {:<16} {:<14}", p.key, p.type, default_of(p));
    if (!p.unit.empty()) line += " [" + p.unit + "]";
    line += " " + p.text;
    if (const std::string a = allowed(p); !a.empty()) line += " (" + a + ")";
    out << line << "\n";
  }
}

}  // namespace

int write_param_docs(const std::vector<const harness::SolverInfo*>& solvers, bool markdown, std::ostream& out,
                     std::ostream& errors) {
  if (markdown)
    out << "# Parameters of the solvers\n\n"
           "Generated from the documentation tables in the code that reads each parameter by\n"
           "`scripts/update-param-docs.sh` (`lumiflow list --solvers --params --markdown`); do not edit.\n"
           "A test fails when this file is stale. `default` is the value a key has when the\n"
           "experiment and its scene leave it out; `allowed` lists the bounds and the checks\n"
           "the solver applies (a value outside them is an error naming the key).\n";
  int problems = 0;
  for (const harness::SolverInfo* s : solvers) {
    const SolverParamDocs d = document_solver(*s);
    for (const std::string& p : d.problems) errors << "error: solver " << s->name << ": " << p << "\n";
    problems += static_cast<int>(d.problems.size());
    if (markdown) write_markdown(d, out);
    else write_text(d, out);
  }
  return problems;
}

}  // namespace lumiflow
