#include "core/did_you_mean.hpp"

#include <algorithm>
#include <cctype>

namespace swimcont {

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates, std::string otherwise,
                         std::string_view prefix) {
  const std::string s = closest_match(word, candidates);
  if (s.empty() || s == word) return otherwise;
  return "; did you mean '" + std::string(prefix) + s + "'?";
}

size_t edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment distance (Levenshtein plus adjacent transpositions, the commonest
  // typo: "omgea"), case-insensitive.
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  const size_t m = a.size(), n = b.size();
  std::vector<std::vector<size_t>> d(m + 1, std::vector<size_t>(n + 1));
  for (size_t i = 0; i <= m; ++i) d[i][0] = i;
  for (size_t j = 0; j <= n; ++j) d[0][j] = j;
  for (size_t i = 1; i <= m; ++i)
    for (size_t j = 1; j <= n; ++j) {
      const size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[m][n];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  // Close enough to be a typo: up to a third of the word's letters, at least 1, at most 3.
  const size_t limit = std::clamp<size_t>(word.size() / 3, 1, 3);
  std::string best;
  size_t best_distance = limit + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace swimcont
