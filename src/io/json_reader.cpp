#include "src/io/json_reader.h"

#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "src/io/stereo_pair.h"

namespace zdepth {

JsonDocument::JsonDocument(nlohmann::json value, std::string name)
    : value_(std::move(value)), name_(std::move(name)) {}

const nlohmann::json* JsonDocument::Find(const std::string& path) const {
  const nlohmann::json* v = &value_;
  if (path.empty()) return v;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = path.find('.', begin);
    const std::string key = path.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (!v->is_object()) return nullptr;
    const auto it = v->find(key);
    if (it == v->end()) return nullptr;
    v = &*it;
    if (end == std::string::npos) return v;
    begin = end + 1;
  }
}

double JsonDocument::NumberAt(const std::string& path) const {
  const nlohmann::json* v = Find(path);
  return v != nullptr && v->is_number() ? v->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

const nlohmann::json& JsonDocument::Require(const std::string& path) const {
  const nlohmann::json* v = Find(path);
  if (v == nullptr) throw InputError("'" + name_ + "': no key '" + path + "'");
  return *v;
}

double JsonDocument::RequireNumber(const std::string& path) const {
  const nlohmann::json& v = Require(path);
  if (!v.is_number()) {
    throw InputError("'" + name_ + "': '" + path + "' is " + std::string(v.type_name()) + ", not a number");
  }
  return v.get<double>();
}

std::string JsonDocument::RequireString(const std::string& path) const {
  const nlohmann::json& v = Require(path);
  if (!v.is_string()) {
    throw InputError("'" + name_ + "': '" + path + "' is " + std::string(v.type_name()) + ", not a string");
  }
  return v.get<std::string>();
}

JsonDocument ParseJson(const std::string& text, const std::string& name) {
  try {
    return JsonDocument(nlohmann::json::parse(text), name);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + name + "': malformed JSON: " + std::string(e.what()));
  }
}

JsonDocument ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError("error while reading '" + path + "'");
  return ParseJson(buffer.str(), path);
}

}  // namespace zdepth
