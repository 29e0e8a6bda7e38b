// SPDX-License-Identifier: Apache-2.0
#include "util/csv_reader.h"

#include <algorithm>
#include <charconv>

#include "util/errors.h"

namespace nbv {
namespace {

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  return text;
}

void Split(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields->push_back(Trim(line.substr(start)));
      return;
    }
    fields->push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

template <typename T>
std::optional<T> ParseNumber(std::string_view text) {
  text = Trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<double> ParseDouble(std::string_view text) { return ParseNumber<double>(text); }
std::optional<int64_t> ParseInt64(std::string_view text) { return ParseNumber<int64_t>(text); }
std::optional<uint64_t> ParseUInt64(std::string_view text) { return ParseNumber<uint64_t>(text); }

CsvReader::CsvReader(const std::string& path) : reader_(path) {
  std::string header_line;
  while (reader_.Next(&header_line)) {
    if (!Trim(header_line).empty()) break;
  }
  if (Trim(header_line).empty()) throw ParseError(path, "empty file: expected a CSV header");
  std::vector<std::string_view> names;
  Split(header_line, &names);
  for (size_t i = 0; i < names.size(); ++i) {
    header_.emplace_back(names[i]);
    column_of_.emplace(header_.back(), static_cast<int>(i));
  }
}

int CsvReader::Column(const std::string& name) const {
  const auto it = column_of_.find(name);
  return it == column_of_.end() ? kAbsent : it->second;
}

int CsvReader::RequireColumn(const std::string& name) const {
  const int column = Column(name);
  if (column == kAbsent) {
    throw ParseError(path(), 1, "", "missing required column '" + name + "'");
  }
  return column;
}

bool CsvReader::Next() {
  while (reader_.Next(&line_)) {
    if (Trim(line_).empty()) continue;
    Split(line_, &fields_);
    return true;
  }
  return false;
}

void CsvReader::Fail(int column, const std::string& what) const {
  const std::string field = column >= 0 && column < static_cast<int>(header_.size())
                                ? "column '" + header_[column] + "'"
                                : "";
  throw ParseError(path(), line_number(), field, what);
}

std::string_view CsvReader::String(int column) const {
  if (column < 0 || column >= static_cast<int>(fields_.size())) {
    Fail(column,
         "row has " + std::to_string(fields_.size()) + " fields, expected at least " +
             std::to_string(column + 1));
  }
  return fields_[column];
}

double CsvReader::Double(int column) const {
  const std::string_view text = String(column);
  const std::optional<double> value = ParseDouble(text);
  if (!value) Fail(column, "not a number: '" + std::string(text) + "'");
  return *value;
}

std::optional<double> CsvReader::OptionalDouble(int column) const {
  if (column == kAbsent || column >= static_cast<int>(fields_.size())) return std::nullopt;
  if (fields_[column].empty()) return std::nullopt;
  return Double(column);
}

int64_t CsvReader::Int64(int column) const {
  const std::string_view text = String(column);
  const std::optional<int64_t> value = ParseInt64(text);
  if (!value) Fail(column, "not an integer: '" + std::string(text) + "'");
  return *value;
}

uint64_t CsvReader::UInt64(int column) const {
  const std::string_view text = String(column);
  const std::optional<uint64_t> value = ParseUInt64(text);
  if (!value) Fail(column, "not a non-negative integer: '" + std::string(text) + "'");
  return *value;
}

std::vector<std::string> SplitList(std::string_view text, char separator) {
  std::vector<std::string> items;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t end = std::min(text.find(separator, begin), text.size());
    if (end > begin) items.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return items;
}

}  // namespace nbv
