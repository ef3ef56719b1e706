#ifndef ZDEPTH_SRC_IO_JSON_READER_H_
#define ZDEPTH_SRC_IO_JSON_READER_H_

// Reading the project's own result files (metrics.json, stats.json, summary.json) back, for
// study_report, quick_summary and scaling_model: nlohmann::json (Debian's nlohmann-json3-dev)
// behind a thin document that remembers the file it came from, so that every error names
// the file and the key. null is how the writers (src/io/json_writer.h) store a non-finite
// number; NumberAt reads it as NaN.

#include <string>

#include <nlohmann/json.hpp>

namespace zdepth {

class JsonDocument {
 public:
  JsonDocument() = default;  // an absent document: null, no name
  JsonDocument(nlohmann::json value, std::string name);

  const nlohmann::json& value() const { return value_; }
  const std::string& name() const { return name_; }  // the file (or what ParseJson was told)
  bool is_object() const { return value_.is_object(); }

  // The value at a dotted path of object keys ("confidence.abs_rel.ause"), or nullptr if a
  // key on the way is missing or its parent is not an object. (A key that itself holds a
  // '.', such as "bad0.5", is reached through value().)
  const nlohmann::json* Find(const std::string& path) const;
  // The number at path; NaN if it is null or missing (the figures a run may lack).
  double NumberAt(const std::string& path) const;
  // The number / string at path; throws InputError (src/io/stereo_pair.h) naming the file
  // and the key if it is missing or of another type.
  double RequireNumber(const std::string& path) const;
  std::string RequireString(const std::string& path) const;

 private:
  const nlohmann::json& Require(const std::string& path) const;

  nlohmann::json value_;
  std::string name_;
};

// Throws InputError naming `name` and nlohmann's description (line, column) on malformed text.
JsonDocument ParseJson(const std::string& text, const std::string& name);
// Throws InputError naming the file if it cannot be read or parsed.
JsonDocument ReadJsonFile(const std::string& path);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_JSON_READER_H_
