#include "core/param_reader.h"

#include "core/read_file.h"

#include <cstdio>

namespace lumiflow {

std::string describe_json(const Json& value) {
  std::string s = value.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

ParamReader::ParamReader(const Json& object, std::string pointer, std::filesystem::path base_dir,
                         std::filesystem::path source_file)
    : object_(&object),
      pointer_(std::move(pointer)),
      base_dir_(std::move(base_dir)),
      source_file_(std::move(source_file)),
      dependencies_(std::make_shared<std::vector<std::filesystem::path>>()),
      memory_(std::make_shared<MemoryEstimate>()) {
  if (!object.is_object())
    throw fail(pointer_.empty() ? "/" : pointer_, "expected an object, got " + describe_json(object));
}

ParamReader ParamReader::for_documentation(ParamDocRecorder& docs) {
  ParamReader r(empty_json_object());
  r.docs_ = &docs;
  return r;
}

std::string format_bytes(double bytes) {
  char text[32];
  if (bytes >= 1e9) std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  else if (bytes >= 1e6) std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  else std::snprintf(text, sizeof text, "%.0f kB", bytes / 1e3);
  return text;
}

std::string MemoryEstimate::over_limit() const {
  const Item& big = *largest();
  return "this case would need about " + format_bytes(total()) + " (" + format_bytes(big.bytes) + " " + big.what +
         "), over the memory limit of " + format_bytes(limit) + " (--max-memory)";
}

void ParamReader::estimate_memory(const std::string& key, double bytes, std::string what) const {
  if (docs_) return;  // the defaults' sizes say nothing about a case
  memory_->items.push_back({pointer_of(key), std::move(what), bytes, source_file_});
  if (memory_->limit > 0 && !(memory_->total() <= memory_->limit)) throw fail(pointer_of(key), memory_->over_limit());
}

std::string ParamReader::escape(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

const Json* ParamReader::find(const std::string& key) {
  known_.insert(key);
  auto it = object_->find(key);
  if (it == object_->end()) return nullptr;
  read_.insert(key);
  return &*it;
}

void ParamReader::check(const std::string& key, bool ok, const std::string& expected) const {
  if (docs_) {
    docs_->add_constraint(pointer_of(key), expected);
    return;
  }
  if (ok) return;
  auto it = object_->find(key);
  throw fail(pointer_of(key),
                   "expected " + expected + (it != object_->end() ? ", got " + describe_json(*it) : ""));
}

ParamReader ParamReader::child(const std::string& key) const {
  known_.insert(key);
  auto it = object_->find(key);
  if (it == object_->end() && docs_) {
    docs_->record(pointer_of(key), "object", "");
    ParamReader r(empty_json_object(), pointer_of(key), base_dir_);
    r.share_records_with(*this);
    return r;
  }
  if (it == object_->end()) throw fail(pointer_of(key), "required object is missing");
  read_.insert(key);
  if (!it->is_object()) throw fail(pointer_of(key), "expected an object, got " + describe_json(*it));
  ParamReader r(*it, pointer_of(key), base_dir_);
  r.share_records_with(*this);
  r.source_file_ = source_file_;
  return r;
}

std::vector<ParamReader> ParamReader::children(const std::string& key) const {
  known_.insert(key);
  auto it = object_->find(key);
  std::vector<ParamReader> out;
  if (it == object_->end() && docs_) {  // one element documents the keys of every element
    docs_->record(pointer_of(key), "list of objects", "");
    out.emplace_back(empty_json_object(), pointer_of(key) + "/*", base_dir_);
    out.back().share_records_with(*this);
    return out;
  }
  if (it == object_->end()) return out;
  read_.insert(key);
  if (!it->is_array()) throw fail(pointer_of(key), "expected an array of objects, got " + describe_json(*it));
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string ptr = pointer_of(key) + "/" + std::to_string(i);
    if (!(*it)[i].is_object()) throw fail(ptr, "expected an object, got " + describe_json((*it)[i]));
    ParamReader r((*it)[i], ptr, base_dir_);
    r.share_records_with(*this);
    r.source_file_ = source_file_;
    out.push_back(std::move(r));
  }
  return out;
}

ParamReader& ParamReader::get_path(const std::string& key, std::filesystem::path& out) {
  if (docs_) docs_->record(pointer_of(key), "file", out.empty() ? "" : Json(out.string()).dump());
  const Json* v = find(key);
  if (!v) return *this;
  if (!v->is_string()) throw fail(pointer_of(key), "expected a file path (string), got " + describe_json(*v));
  const std::string text = v->get<std::string>();
  if (text.empty()) throw fail(pointer_of(key), "expected a file path, got an empty string");
  if (text.find('\0') != std::string::npos)
    throw fail(pointer_of(key), "expected a file path, got one with a NUL character");
  std::filesystem::path p = text;
  if (p.is_relative()) p = base_dir_ / p;
  if (const std::string problem = regular_file_problem(p); !problem.empty())
    throw fail(pointer_of(key), "expected an existing regular file, but " + p.lexically_normal().string() + " " + problem);
  out = p.lexically_normal();
  dependencies_->push_back(out);
  return *this;
}

void ParamReader::finish() const {
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    if (read_.count(it.key()) == 0) {
      std::string known;
      for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
      throw fail(pointer_of(it.key()),
                       "unknown key \"" + it.key() + "\"" + (known.empty() ? "" : " (expected one of: " + known + ")"));
    }
  }
}

}  // namespace lumiflow
