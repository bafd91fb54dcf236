// What the benchmark programs share in reading their command lines.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace swimcont::bench {

// The comma-separated items of an option's value ("12,24,48"), empty items dropped.
inline std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace swimcont::bench
