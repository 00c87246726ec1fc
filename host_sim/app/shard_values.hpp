// A text of named values, one "name value..." line each: the shard
// manifest and the shards' totals (docs/closed-loop.md, "Sharding and
// merging"). Numbers are written so that they read back to the same bits
// (a double as %.17g, which strtod returns exactly; an integer whole), so a
// merge computes from a shard's figures what the shard itself held.
// Reading is strict: every line ended (a truncated file is refused), each
// name a single line unless read with all(), each number the whole token;
// errors name the source and the line.
#pragma once
#include <string>
#include <vector>

namespace loom::host {

class ValueWriter {
 public:
  // `value` must not hold a newline (false, and nothing written, when it does).
  bool text(const std::string& name, const std::string& value);
  void integer(const std::string& name, long long value);
  void real(const std::string& name, double value);
  // The count, then the values.
  void reals(const std::string& name, const std::vector<double>& values);
  void integers(const std::string& name, const std::vector<long long>& values);
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

class ValueReader {
 public:
  // False when a line is not ended by '\n' (truncated) or has no name;
  // `source` names the text in the errors ("B2/shard.manifest").
  bool parse(const std::string& text, const std::string& source, std::string* error);

  // The one line called `name`: false when it is missing, given twice or not of the type.
  bool text(const std::string& name, std::string* value, std::string* error) const;
  bool integer(const std::string& name, long long* value, std::string* error) const;
  bool real(const std::string& name, double* value, std::string* error) const;
  bool reals(const std::string& name, std::vector<double>* values, std::string* error) const;
  bool integers(const std::string& name, std::vector<long long>* values, std::string* error) const;
  // integers() each 0 to INT_MAX: counts of a run.
  bool counts(const std::string& name, std::vector<long long>* values, std::string* error) const;
  // Every line called `name`, in order (the values' text).
  std::vector<std::string> all(const std::string& name) const;
  // The same as integer(), for an int in [min, max].
  bool bounded(const std::string& name, long long min, long long max, int* value, std::string* error) const;

  // "SOURCE: what" and false, for a caller's own check of a value read here.
  bool refuse(const std::string& what, std::string* error) const;

 private:
  struct Line {
    std::string name, value;
    int number = 0;  // 1-based
  };
  const Line* only(const std::string& name, std::string* error) const;
  bool words(const std::string& name, std::vector<std::string>* out, std::string* error) const;

  std::string source_;
  std::vector<Line> lines_;
};

// One CSV row of exact values (a shard's per-item records, merged by the
// CSV merger): fields joined by commas, doubles as above; text loses its
// newlines (a row is one line), and only the last field may hold commas.
class FieldWriter {
 public:
  FieldWriter& real(double v);
  FieldWriter& integer(long long v);
  FieldWriter& text(const std::string& v);
  const std::string& row() const { return row_; }

 private:
  void next();
  std::string row_;
  bool first_ = true;
};
// Reads such a row field by field: `fields` of them, the last to the row's
// end. Once a read fails every later one fails, and ok() is false.
class FieldReader {
 public:
  FieldReader(const std::string& row, std::size_t fields);
  bool real(double* v);
  bool integer(long long* v);
  bool integer(long long min, long long max, int* v);
  bool flag(bool* v);  // 0 or 1
  bool text(std::string* v);
  // Every field read and nothing failed.
  bool ok() const { return ok_ && next_ == fields_.size(); }

 private:
  const std::string* take();
  std::vector<std::string> fields_;
  std::size_t next_ = 0;
  bool ok_ = true;
};

// The text a double is written as here: %.17g, or "inf", "-inf", "nan".
std::string exact_real_text(double v);

// Reads `path` as a value file whose first line is "MAGIC FORMAT" (a
// shard's totals): false, naming the file, when it is not whole or not of
// this kind and format.
bool read_value_file(const std::string& path, const std::string& magic, long long format, ValueReader* reader,
                     std::string* error);

// The whole of a double's and an integer's text as written above; false when
// `text` is not exactly one ("inf", "-inf" and "nan" are read as written).
bool read_real(const std::string& text, double* value);
bool read_integer(const std::string& text, long long* value);
// Splits on single blanks.
std::vector<std::string> split_words(const std::string& text);

}  // namespace loom::host
