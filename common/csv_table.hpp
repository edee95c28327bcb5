// Reading and writing the small CSV tables nvs exchanges with users. Reading checks the header
// against the expected columns and every value for being a finite number, and names the file,
// line and column of anything wrong (InputError, exit status 2).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace nvs {

struct CsvTable {
  std::filesystem::path source;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> line_numbers;  // 1-based line of each row in the file, for error messages

  // Index of a column by name; -1 if absent.
  int column(const std::string& name) const;
};

// Reads a numeric CSV whose header must start with `required` columns in that order; further
// columns named in `optional` may follow (in any order). Blank lines are skipped.
CsvTable read_numeric_csv(const std::filesystem::path& path, const std::vector<std::string>& required,
                          const std::vector<std::string>& optional = {});

// Builds CSV text row by row; doubles are written in shortest round-trip form.
class CsvText {
 public:
  explicit CsvText(const std::vector<std::string>& header);
  CsvText& operator<<(double value);
  CsvText& operator<<(long long value);
  CsvText& operator<<(const std::string& value);
  void end_row();
  const std::string& text() const { return text_; }

 private:
  void separator();
  std::string text_;
  bool row_started_ = false;
};

}  // namespace nvs
