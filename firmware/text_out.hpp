// Formatted text to a caller's buffer or to a FILE*, with snprintf's rules:
// the buffer always ends in '\0', a report that does not fit is cut and says
// so (truncated()), and nothing is allocated. Shared by the budget report and
// the memory map so each is written once for both destinations.
#pragma once
#include <cstddef>
#include <cstdio>

namespace loom::fw {

class TextOut {
 public:
  TextOut(char* buffer, std::size_t capacity);
  explicit TextOut(std::FILE* file);
  TextOut(const TextOut&) = delete;
  TextOut& operator=(const TextOut&) = delete;

  void print(const char* format, ...) __attribute__((format(printf, 2, 3)));

  // Characters written so far, or that a large enough buffer would hold.
  std::size_t length() const { return length_; }
  // The buffer was too small, or the FILE* refused a write.
  bool truncated() const { return truncated_; }

 private:
  char* buffer_ = nullptr;
  std::size_t capacity_ = 0;
  std::FILE* file_ = nullptr;
  std::size_t length_ = 0;
  bool truncated_ = false;
};

}  // namespace loom::fw
