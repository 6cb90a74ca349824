#include "core/param_reader.h"

namespace lumiflow {

std::string describe_json(const Json& value) {
  std::string s = value.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

ParamReader::ParamReader(const Json& object, std::string pointer, std::filesystem::path base_dir)
    : object_(&object),
      pointer_(std::move(pointer)),
      base_dir_(std::move(base_dir)),
      dependencies_(std::make_shared<std::vector<std::filesystem::path>>()) {
  if (!object.is_object())
    throw ParamError(pointer_.empty() ? "/" : pointer_, "expected an object, got " + describe_json(object));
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
  if (ok) return;
  auto it = object_->find(key);
  throw ParamError(pointer_of(key),
                   "expected " + expected + (it != object_->end() ? ", got " + describe_json(*it) : ""));
}

ParamReader ParamReader::child(const std::string& key) const {
  known_.insert(key);
  auto it = object_->find(key);
  if (it == object_->end()) throw ParamError(pointer_of(key), "required object is missing");
  read_.insert(key);
  ParamReader r(*it, pointer_of(key), base_dir_);
  r.dependencies_ = dependencies_;
  return r;
}

std::vector<ParamReader> ParamReader::children(const std::string& key) const {
  known_.insert(key);
  auto it = object_->find(key);
  std::vector<ParamReader> out;
  if (it == object_->end()) return out;
  read_.insert(key);
  if (!it->is_array()) throw ParamError(pointer_of(key), "expected an array of objects, got " + describe_json(*it));
  for (std::size_t i = 0; i < it->size(); ++i) {
    ParamReader r((*it)[i], pointer_of(key) + "/" + std::to_string(i), base_dir_);
    r.dependencies_ = dependencies_;
    out.push_back(std::move(r));
  }
  return out;
}

ParamReader& ParamReader::get_path(const std::string& key, std::filesystem::path& out) {
  const Json* v = find(key);
  if (!v) return *this;
  if (!v->is_string()) throw ParamError(pointer_of(key), "expected a file path (string), got " + describe_json(*v));
  std::filesystem::path p = v->get<std::string>();
  if (p.is_relative()) p = base_dir_ / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec))
    throw ParamError(pointer_of(key), "expected an existing file, but " + p.lexically_normal().string() +
                                          " does not exist");
  out = p.lexically_normal();
  dependencies_->push_back(out);
  return *this;
}

void ParamReader::finish() const {
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    if (read_.count(it.key()) == 0) {
      std::string known;
      for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
      throw ParamError(pointer_of(it.key()),
                       "unknown key \"" + it.key() + "\"" + (known.empty() ? "" : " (expected one of: " + known + ")"));
    }
  }
}

}  // namespace lumiflow
