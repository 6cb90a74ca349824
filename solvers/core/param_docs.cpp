#include "core/param_docs.h"

#include <algorithm>
#include <set>

namespace lumiflow {

std::string ParamDocRecorder::display_key(const std::string& pointer) {
  std::string out;
  std::size_t i = pointer.empty() || pointer[0] != '/' ? 0 : 1;
  while (i <= pointer.size()) {
    const std::size_t end = std::min(pointer.find('/', i), pointer.size());
    std::string token = pointer.substr(i, end - i);
    // Undo the JSON pointer escapes (~1 is '/', ~0 is '~').
    for (std::size_t p; (p = token.find("~1")) != std::string::npos;) token.replace(p, 2, "/");
    for (std::size_t p; (p = token.find("~0")) != std::string::npos;) token.replace(p, 2, "~");
    if (token == "*") out += "[]";
    else if (!token.empty()) out += (out.empty() ? "" : ".") + token;
    i = end + 1;
  }
  return out;
}

DocumentedParam* ParamDocRecorder::find(const std::string& key) {
  auto it = index_.find(key);
  return it == index_.end() ? nullptr : &params_[it->second];
}

void ParamDocRecorder::record(const std::string& pointer, std::string type, std::string default_value) {
  const std::string key = display_key(pointer);
  if (DocumentedParam* p = find(key)) {  // the first read of a key documents it
    if (p->type.empty()) {              // a check came before it
      p->type = std::move(type);
      p->default_value = std::move(default_value);
    }
    return;
  }
  index_[key] = params_.size();
  params_.push_back({key, std::move(type), std::move(default_value), {}, false, {}, {}});
}

void ParamDocRecorder::add_constraint(const std::string& pointer, std::string constraint) {
  DocumentedParam* p = find(display_key(pointer));
  if (!p) {  // a check on a key that no get reads (a derived quantity named after it)
    record(pointer, "", "");
    p = find(display_key(pointer));
  }
  if (std::find(p->constraints.begin(), p->constraints.end(), constraint) == p->constraints.end())
    p->constraints.push_back(std::move(constraint));
}

void ParamDocRecorder::mark_required(const std::string& pointer) {
  if (DocumentedParam* p = find(display_key(pointer))) p->required = true;
}

void ParamDocRecorder::add_table(const std::string& pointer, std::span<const ParamDoc> table) {
  const std::string prefix = display_key(pointer);
  for (const auto& [p, t] : tables_)
    if (p == prefix && t.data() == table.data()) return;
  tables_.emplace_back(prefix, table);
}

const ParamDoc* ParamDocRecorder::entry_for(const std::string& key) const {
  for (const auto& [prefix, table] : tables_)
    for (const ParamDoc& d : table) {
      const std::string full = prefix.empty() ? std::string(d.key) : prefix + "." + std::string(d.key);
      if (full == key) return &d;
    }
  return nullptr;
}

std::vector<DocumentedParam> ParamDocRecorder::params() const {
  std::vector<DocumentedParam> out = params_;
  for (DocumentedParam& p : out)
    if (const ParamDoc* d = entry_for(p.key)) {
      p.unit = d->unit;
      p.text = d->text;
    }
  return out;
}

std::vector<std::string> ParamDocRecorder::problems() const {
  std::vector<std::string> out;
  for (const DocumentedParam& p : params_)
    if (!entry_for(p.key)) out.push_back("key \"" + p.key + "\" is read but not documented");
  std::set<std::string> seen;
  for (const auto& [prefix, table] : tables_)
    for (const ParamDoc& d : table) {
      const std::string full = prefix.empty() ? std::string(d.key) : prefix + "." + std::string(d.key);
      if (!index_.count(full) && seen.insert(full).second)
        out.push_back("documented key \"" + full + "\" is never read");
      if (d.text.empty()) out.push_back("documented key \"" + full + "\" has no description");
    }
  return out;
}

}  // namespace lumiflow
