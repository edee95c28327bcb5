#include "csv_table.hpp"

#include "error.hpp"
#include "number_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace nvs {

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? "," : "") + names[i];
  return out;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

CsvTable read_numeric_csv(const std::filesystem::path& path, const std::vector<std::string>& required,
                          const std::vector<std::string>& optional) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open file");
  CsvTable table;
  table.source = path;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw InputError(path.string() + ": file is empty (expected header " + join(required) + ")");
  table.header = split_fields(line);
  bool header_ok = table.header.size() >= required.size() &&
                   std::equal(required.begin(), required.end(), table.header.begin());
  for (std::size_t i = required.size(); header_ok && i < table.header.size(); ++i) {
    header_ok = std::find(optional.begin(), optional.end(), table.header[i]) != optional.end();
  }
  if (!header_ok) {
    throw InputError(path.string() + ":" + std::to_string(line_number) + ": header is '" + trim(line) +
                     "', expected '" + join(required) + "'" +
                     (optional.empty() ? std::string() : " optionally followed by any of " + join(optional)));
  }
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) continue;
    const auto fields = split_fields(line);
    if (fields.size() != table.header.size()) {
      throw InputError(path.string() + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                       " fields, expected " + std::to_string(table.header.size()));
    }
    std::vector<double> row;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double value = 0.0;
      const auto& f = fields[c];
      const auto result = std::from_chars(f.data(), f.data() + f.size(), value);
      if (f.empty() || result.ec != std::errc() || result.ptr != f.data() + f.size() || !std::isfinite(value)) {
        throw InputError(path.string() + ":" + std::to_string(line_number) + ": column '" + table.header[c] +
                         "' has value '" + f + "', expected a finite number");
      }
      row.push_back(value);
    }
    table.rows.push_back(std::move(row));
    table.line_numbers.push_back(line_number);
  }
  return table;
}

CsvText::CsvText(const std::vector<std::string>& header) {
  text_ = join(header) + "\n";
}

void CsvText::separator() {
  if (row_started_) text_ += ',';
  row_started_ = true;
}

CsvText& CsvText::operator<<(double value) {
  separator();
  text_ += format_double(value);
  return *this;
}

CsvText& CsvText::operator<<(long long value) {
  separator();
  text_ += std::to_string(value);
  return *this;
}

CsvText& CsvText::operator<<(const std::string& value) {
  separator();
  text_ += value;
  return *this;
}

void CsvText::end_row() {
  text_ += '\n';
  row_started_ = false;
}

}  // namespace nvs
