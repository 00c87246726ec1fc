// See shard_values.hpp.
#include "host_sim/app/shard_values.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/decimal_number.hpp"
#include "host_sim/scoring/csv_fields.hpp"

namespace loom::host {

bool ValueWriter::text(const std::string& name, const std::string& value) {
  if (value.find('\n') != std::string::npos || name.find_first_of(" \n") != std::string::npos) return false;
  text_ += name;
  if (!value.empty()) text_ += " " + value;
  text_ += "\n";
  return true;
}

std::string exact_real_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void ValueWriter::integer(const std::string& name, long long value) { text(name, std::to_string(value)); }
void ValueWriter::real(const std::string& name, double value) { text(name, exact_real_text(value)); }

void ValueWriter::reals(const std::string& name, const std::vector<double>& values) {
  std::string line = std::to_string(values.size());
  for (double v : values) line += " " + exact_real_text(v);
  text(name, line);
}

void ValueWriter::integers(const std::string& name, const std::vector<long long>& values) {
  std::string line = std::to_string(values.size());
  for (long long v : values) line += " " + std::to_string(v);
  text(name, line);
}

bool read_real(const std::string& text, double* value) {
  if (text == "nan" || text == "inf" || text == "-inf") {
    *value = text == "nan" ? std::numeric_limits<double>::quiet_NaN()
                           : (text == "inf" ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
    return true;
  }
  return parse_decimal(text.c_str(), text.size(), value) == DecimalParse::kOk;
}

bool read_integer(const std::string& text, long long* value) {
  const std::size_t digits = text.size() - (text.size() > 0 && text[0] == '-' ? 1 : 0);
  if (digits == 0 || digits > 18) return false;
  for (std::size_t i = text.size() - digits; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') return false;
  *value = std::strtoll(text.c_str(), nullptr, 10);
  return true;
}

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find(' ', start);
    words.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return words;
}

bool ValueReader::parse(const std::string& text, const std::string& source, std::string* error) {
  source_ = source;
  lines_.clear();
  std::size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos)
      return refuse("line " + std::to_string(number) + " is not ended (the file is truncated)", error);
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    const std::size_t blank = line.find(' ');
    Line l;
    l.name = line.substr(0, blank);
    l.value = blank == std::string::npos ? "" : line.substr(blank + 1);
    l.number = number;
    if (l.name.empty()) return refuse("line " + std::to_string(number) + " has no name", error);
    lines_.push_back(l);
  }
  return true;
}

bool ValueReader::refuse(const std::string& what, std::string* error) const {
  if (error != nullptr) *error = source_ + ": " + what;
  return false;
}

const ValueReader::Line* ValueReader::only(const std::string& name, std::string* error) const {
  const Line* found = nullptr;
  for (const Line& l : lines_) {
    if (l.name != name) continue;
    if (found != nullptr) {
      refuse("'" + name + "' given twice (lines " + std::to_string(found->number) + " and " +
                 std::to_string(l.number) + ")",
             error);
      return nullptr;
    }
    found = &l;
  }
  if (found == nullptr) refuse("no '" + name + "' line", error);
  return found;
}

bool ValueReader::text(const std::string& name, std::string* value, std::string* error) const {
  const Line* l = only(name, error);
  if (l == nullptr) return false;
  *value = l->value;
  return true;
}

bool ValueReader::integer(const std::string& name, long long* value, std::string* error) const {
  const Line* l = only(name, error);
  if (l == nullptr) return false;
  if (!read_integer(l->value, value))
    return refuse("line " + std::to_string(l->number) + ": '" + name + "' is not a whole number", error);
  return true;
}

bool ValueReader::bounded(const std::string& name, long long min, long long max, int* value,
                          std::string* error) const {
  long long v = 0;
  if (!integer(name, &v, error)) return false;
  if (v < min || v > max)
    return refuse("'" + name + "' is " + std::to_string(v) + ", not " + std::to_string(min) + " to " +
                      std::to_string(max),
                  error);
  *value = static_cast<int>(v);
  return true;
}

bool ValueReader::real(const std::string& name, double* value, std::string* error) const {
  const Line* l = only(name, error);
  if (l == nullptr) return false;
  if (!read_real(l->value, value))
    return refuse("line " + std::to_string(l->number) + ": '" + name + "' is not a number", error);
  return true;
}

bool ValueReader::words(const std::string& name, std::vector<std::string>* out, std::string* error) const {
  const Line* l = only(name, error);
  if (l == nullptr) return false;
  *out = split_words(l->value);
  long long count = -1;
  if (!read_integer(out->front(), &count) || count < 0 || static_cast<std::size_t>(count) != out->size() - 1)
    return refuse("line " + std::to_string(l->number) + ": '" + name + "' does not hold its count of values", error);
  out->erase(out->begin());
  return true;
}

bool ValueReader::reals(const std::string& name, std::vector<double>* values, std::string* error) const {
  std::vector<std::string> w;
  if (!words(name, &w, error)) return false;
  values->assign(w.size(), 0.0);
  for (std::size_t i = 0; i < w.size(); ++i)
    if (!read_real(w[i], &(*values)[i])) return refuse("'" + name + "': value " + w[i] + " is not a number", error);
  return true;
}

bool ValueReader::integers(const std::string& name, std::vector<long long>* values, std::string* error) const {
  std::vector<std::string> w;
  if (!words(name, &w, error)) return false;
  values->assign(w.size(), 0);
  for (std::size_t i = 0; i < w.size(); ++i)
    if (!read_integer(w[i], &(*values)[i]))
      return refuse("'" + name + "': value " + w[i] + " is not a whole number", error);
  return true;
}

bool ValueReader::counts(const std::string& name, std::vector<long long>* values, std::string* error) const {
  if (!integers(name, values, error)) return false;
  for (long long v : *values)
    if (v < 0 || v > 2147483647) return refuse("'" + name + "': " + std::to_string(v) + " is not a count", error);
  return true;
}

std::vector<std::string> ValueReader::all(const std::string& name) const {
  std::vector<std::string> values;
  for (const Line& l : lines_)
    if (l.name == name) values.push_back(l.value);
  return values;
}

bool read_value_file(const std::string& path, const std::string& magic, long long format, ValueReader* reader,
                     std::string* error) {
  std::string text;
  long long found = 0;
  if (!read_text_file(path, &text, error) || !reader->parse(text, path, error) ||
      !reader->integer(magic, &found, error))
    return false;
  return found == format ||
         reader->refuse(magic + " format " + std::to_string(found) + ", this loom_sim reads format " +
                            std::to_string(format),
                        error);
}

void FieldWriter::next() {
  if (!first_) row_ += ",";
  first_ = false;
}

FieldWriter& FieldWriter::real(double v) {
  next();
  row_ += exact_real_text(v);
  return *this;
}

FieldWriter& FieldWriter::integer(long long v) {
  next();
  row_ += std::to_string(v);
  return *this;
}

FieldWriter& FieldWriter::text(const std::string& v) {
  next();
  for (char c : v) row_ += c == '\n' || c == '\r' ? ' ' : c;
  return *this;
}

FieldReader::FieldReader(const std::string& row, std::size_t fields) {
  std::size_t start = 0;
  while (fields_.size() + 1 < fields) {
    const std::size_t comma = row.find(',', start);
    if (comma == std::string::npos) break;
    fields_.push_back(row.substr(start, comma - start));
    start = comma + 1;
  }
  fields_.push_back(row.substr(start));
  ok_ = fields_.size() == fields;
}

const std::string* FieldReader::take() {
  if (!ok_ || next_ >= fields_.size()) {
    ok_ = false;
    return nullptr;
  }
  return &fields_[next_++];
}

bool FieldReader::real(double* v) {
  const std::string* f = take();
  return ok_ = f != nullptr && read_real(*f, v);
}

bool FieldReader::integer(long long* v) {
  const std::string* f = take();
  return ok_ = f != nullptr && read_integer(*f, v);
}

bool FieldReader::integer(long long min, long long max, int* v) {
  long long n = 0;
  if (!integer(&n) || n < min || n > max) return ok_ = false;
  *v = static_cast<int>(n);
  return true;
}

bool FieldReader::flag(bool* v) {
  int n = 0;
  if (!integer(0, 1, &n)) return false;
  *v = n == 1;
  return true;
}

bool FieldReader::text(std::string* v) {
  const std::string* f = take();
  if (f == nullptr) return false;
  *v = *f;
  return true;
}

}  // namespace loom::host
