#ifndef ZDEPTH_SRC_IO_JSON_WRITER_H_
#define ZDEPTH_SRC_IO_JSON_WRITER_H_

// How the project's result files (metrics.json, summary.json, stats.json, ...) are written:
// with nlohmann::json (Debian's nlohmann-json3-dev), as an nlohmann::ordered_json so the keys
// keep the order they were set in. Doubles are written with round-trip precision; NaN and
// inf become null (nlohmann's rule), which src/io/json_reader.h reads back as NaN. Each result
// type has one function that builds its JSON (e.g. src/eval/disparity_metrics_json.h), used
// by every program that writes it.

#include <string>

#include <nlohmann/json.hpp>

namespace zdepth {

// The text of a result file: two-space indentation ("key": value), one final newline.
// Invalid UTF-8 in a string (a file name, say) is replaced by U+FFFD instead of throwing.
std::string JsonText(const nlohmann::ordered_json& value);

// One line without a newline (JSON Lines: the benchmarks print one record per line).
std::string JsonLine(const nlohmann::ordered_json& value);

// Writes JsonText(value) to path; throws InputError (src/io/stereo_pair.h) naming the file
// if it cannot be opened or written.
void WriteJsonFile(const std::string& path, const nlohmann::ordered_json& value);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_JSON_WRITER_H_
