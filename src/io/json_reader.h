#ifndef ZDEPTH_SRC_IO_JSON_READER_H_
#define ZDEPTH_SRC_IO_JSON_READER_H_

// A small JSON reader for the project's own result files (metrics.json, stats.json), which
// the study's report reads back. RFC 8259 values: objects, arrays, strings (with \" \\ \/
// \b \f \n \r \t and \uXXXX below U+0080), numbers, true, false and null; null is how our
// writers store a non-finite number. OpenCV's FileStorage rejects null, hence this reader.

#include <map>
#include <string>
#include <vector>

namespace zdepth {

struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;               // kArray
  std::map<std::string, JsonValue> members;   // kObject

  // The value at a dotted path of object keys ("confidence.abs_rel.ause"), or null.
  const JsonValue* Find(const std::string& path) const;
  // The number at path; NaN if it is null or missing.
  double NumberAt(const std::string& path) const;
};

// Throws InputError (src/io/stereo_pair.h) naming `name` and the offset on malformed text.
JsonValue ParseJson(const std::string& text, const std::string& name);
// Throws InputError naming the file if it cannot be read or parsed.
JsonValue ReadJsonFile(const std::string& path);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_JSON_READER_H_
