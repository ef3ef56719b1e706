#include "src/io/json_reader.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  JsonValue Document() {
    JsonValue v = Value();
    Space();
    if (i_ != s_.size()) Fail("text after the value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError("'" + name_ + "': malformed JSON at offset " + std::to_string(i_) + ": " + what);
  }
  void Space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  bool Literal(const char* word) {
    const std::size_t n = std::char_traits<char>::length(word);
    if (s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  JsonValue Value() {
    Space();
    if (i_ >= s_.size()) Fail("unexpected end");
    JsonValue v;
    const char c = s_[i_];
    if (c == '{') {
      v.type = JsonValue::Type::kObject;
      ++i_;
      Space();
      if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
      for (;;) {
        Space();
        if (i_ >= s_.size() || s_[i_] != '"') Fail("expected a key");
        const std::string key = String();
        Space();
        if (i_ >= s_.size() || s_[i_] != ':') Fail("expected ':'");
        ++i_;
        v.members[key] = Value();
        Space();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
        Fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.type = JsonValue::Type::kArray;
      ++i_;
      Space();
      if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
      for (;;) {
        v.items.push_back(Value());
        Space();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
        Fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.type = JsonValue::Type::kString;
      v.text = String();
      return v;
    }
    if (Literal("null")) return v;
    if (Literal("true")) { v.type = JsonValue::Type::kBool; v.boolean = true; return v; }
    if (Literal("false")) { v.type = JsonValue::Type::kBool; return v; }
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    if (!(c == '-' || (c >= '0' && c <= '9'))) Fail(std::string("unexpected '") + c + "'");
    v.type = JsonValue::Type::kNumber;
    v.number = std::strtod(begin, &end);
    if (end == begin) Fail("bad number");
    i_ += static_cast<std::size_t>(end - begin);
    return v;
  }
  std::string String() {
    ++i_;  // the opening quote
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') { out += c; continue; }
      if (i_ >= s_.size()) Fail("unterminated escape");
      c = s_[i_++];
      switch (c) {
        case '"': case '\\': case '/': out += c; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (i_ + 4 > s_.size()) Fail("short \\u escape");
          const long code = std::strtol(s_.substr(i_, 4).c_str(), nullptr, 16);
          if (code >= 0x80) Fail("\\u escape above U+007F");
          out += static_cast<char>(code);
          i_ += 4;
          break;
        }
        default: Fail(std::string("unknown escape \\") + c);
      }
    }
    if (i_ >= s_.size()) Fail("unterminated string");
    ++i_;
    return out;
  }

  const std::string& s_;
  const std::string& name_;
  std::size_t i_ = 0;
};

}  // namespace

const JsonValue* JsonValue::Find(const std::string& path) const {
  const JsonValue* v = this;
  std::stringstream keys(path);
  std::string key;
  while (std::getline(keys, key, '.')) {
    if (v->type != Type::kObject) return nullptr;
    const auto it = v->members.find(key);
    if (it == v->members.end()) return nullptr;
    v = &it->second;
  }
  return v;
}

double JsonValue::NumberAt(const std::string& path) const {
  const JsonValue* v = Find(path);
  return v != nullptr && v->type == Type::kNumber ? v->number : std::numeric_limits<double>::quiet_NaN();
}

JsonValue ParseJson(const std::string& text, const std::string& name) { return Parser(text, name).Document(); }

JsonValue ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseJson(buffer.str(), path);
}

}  // namespace zdepth
