// Levenshtein distance between two short names, for "did you mean" hints
// (loom_flight's config keys, loom_sim's options). No heap: two rows on
// the stack; names longer than kMaxEditDistanceChars are cut there.
#pragma once
#include <cstring>

namespace loom {

inline constexpr int kMaxEditDistanceChars = 63;

inline int edit_distance(const char* a, const char* b) {
  constexpr int kMax = kMaxEditDistanceChars;
  const int n = static_cast<int>(std::strlen(a)) < kMax ? static_cast<int>(std::strlen(a)) : kMax;
  const int m = static_cast<int>(std::strlen(b)) < kMax ? static_cast<int>(std::strlen(b)) : kMax;
  int prev[kMax + 1], cur[kMax + 1];
  for (int j = 0; j <= m; ++j) prev[j] = j;
  for (int i = 1; i <= n; ++i) {
    cur[0] = i;
    for (int j = 1; j <= m; ++j) {
      const int substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      const int insert_or_delete = prev[j] + 1 < cur[j - 1] + 1 ? prev[j] + 1 : cur[j - 1] + 1;
      cur[j] = substitute < insert_or_delete ? substitute : insert_or_delete;
    }
    std::memcpy(prev, cur, sizeof(int) * static_cast<unsigned>(m + 1));
  }
  return prev[m];
}

}  // namespace loom
