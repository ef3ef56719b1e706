#include "src/io/json_writer.h"

#include <fstream>

#include "src/io/stereo_pair.h"

namespace zdepth {

std::string JsonText(const nlohmann::ordered_json& value) {
  return value.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string JsonLine(const nlohmann::ordered_json& value) {
  return value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

void WriteJsonFile(const std::string& path, const nlohmann::ordered_json& value) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  out << JsonText(value);
  out.close();
  if (!out) throw InputError("error while writing '" + path + "'");
}

}  // namespace zdepth
