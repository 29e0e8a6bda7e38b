// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "util/line_reader.h"

namespace nbv {

// Streams a comma-separated file (plain or gzip) whose first line is a header. Columns are
// looked up by header name, so extra columns and any column order are accepted. Every
// conversion error throws ParseError with file, line and column name. Quoted fields are not
// supported: none of the Aria CSV formats uses them.
class CsvReader {
 public:
  static constexpr int kAbsent = -1;

  // Reads the header. Throws ParseError if the file is missing or empty.
  explicit CsvReader(const std::string& path);

  // Index of a column, or kAbsent.
  int Column(const std::string& name) const;
  // Index of a column; throws ParseError("missing required column ...") if absent.
  int RequireColumn(const std::string& name) const;

  // Advances to the next non-blank row. Returns false at the end of the file.
  bool Next();

  // Accessors for the current row. Each throws ParseError if the field is missing or malformed.
  std::string_view String(int column) const;
  double Double(int column) const;
  // Like Double, but an absent column (kAbsent) or empty field gives nullopt.
  std::optional<double> OptionalDouble(int column) const;
  int64_t Int64(int column) const;
  uint64_t UInt64(int column) const;

  int64_t line_number() const { return reader_.line_number(); }
  const std::string& path() const { return reader_.path(); }
  const std::vector<std::string>& header() const { return header_; }

  // Throws ParseError for the current line with the given column's name.
  [[noreturn]] void Fail(int column, const std::string& what) const;

 private:
  LineReader reader_;
  std::vector<std::string> header_;
  std::unordered_map<std::string, int> column_of_;
  std::string line_;
  std::vector<std::string_view> fields_;
};

// Parses a whole string as a double / integer; nullopt if it is not one (leading and
// trailing blanks allowed, a leading '+' allowed).
std::optional<double> ParseDouble(std::string_view text);
std::optional<int64_t> ParseInt64(std::string_view text);
std::optional<uint64_t> ParseUInt64(std::string_view text);

// The non-empty items of a separated list ("a,b,,c" -> a, b, c), as parameters write lists.
std::vector<std::string> SplitList(std::string_view text, char separator = ',');

}  // namespace nbv
