// "Did you mean" for every message that names an unknown word (a YAML key, a parameter, a
// plugin, a keyword argument): the one helper all front ends use.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace swimcont {

// The closest of the candidates within a small edit distance, or "" ("did you mean").
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);
// Every "did you mean" of a message: "; did you mean '<prefix><closest>'?", or `otherwise` when
// no candidate is close (or the closest is the word itself).
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates, std::string otherwise = "",
                         std::string_view prefix = "");
size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace swimcont
