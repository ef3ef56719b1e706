#include "src/io/integer_list.h"

#include <sstream>

#include "src/io/stereo_pair.h"

namespace zdepth {

std::vector<int> ParseIntegerList(const std::string& text, const std::string& flag) {
  std::vector<int> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size()) throw InputError(flag + ": '" + item + "' is not an integer");
    values.push_back(n);
  }
  if (values.empty()) throw InputError(flag + ": empty");
  return values;
}

}  // namespace zdepth
