#include "firmware/text_out.hpp"

#include <cstdarg>

namespace loom::fw {

TextOut::TextOut(char* buffer, std::size_t capacity) : buffer_(buffer), capacity_(capacity) {
  if (buffer_ != nullptr && capacity_ > 0) buffer_[0] = '\0';
  if (buffer_ == nullptr) capacity_ = 0;
}

TextOut::TextOut(std::FILE* file) : file_(file) {
  if (file_ == nullptr) truncated_ = true;
}

void TextOut::print(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  int n = 0;
  if (file_ != nullptr) {
    n = std::vfprintf(file_, format, args);
  } else {
    // Past the end of a full buffer snprintf still counts, writing nothing.
    const std::size_t used = length_ < capacity_ ? length_ : capacity_;
    char* at = capacity_ > 0 ? buffer_ + used : nullptr;
    const std::size_t room = capacity_ > used ? capacity_ - used : 0;
    n = std::vsnprintf(at, room, format, args);
    if (n >= 0 && static_cast<std::size_t>(n) >= room) truncated_ = true;
  }
  va_end(args);
  if (n < 0) {
    truncated_ = true;
    return;
  }
  length_ += static_cast<std::size_t>(n);
}

}  // namespace loom::fw
