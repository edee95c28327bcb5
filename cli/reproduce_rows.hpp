// The rows of `nvs reproduce` (docs/reproduce.md): one thesis result each, with the thesis's value or
// statement, the band nvs's number is held to and where that band comes from, the `nvs` command that
// computes the number, where in its output the number is, and the figures it draws. The rows are data:
// data/reproduce_rows.toml by default, another file with `--rows FILE`. Checked on load: a TOML syntax
// error, an unknown key, a value of the wrong type or a missing one is an InputError of the form
// `FILE:LINE: row 'ID': key 'KEY': reason`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace nvs::cli::reproduce {

// The interval a row's number must fall in; either end may be open.
struct Band {
  std::optional<double> min, max;
  std::string source;  // where the band comes from (thesis, docs, an issue)
};

// Where a row's number is read. Paths may hold {row} (the row's folder in the report) and {from}
// (the row's run folder under --from).
struct ValueSource {
  enum class Kind {
    json,            // the JSON the row's command printed: `pointer`, averaged over an array with reduce = "mean"
    csv_last,        // the last row of `csv`, column `column`
    csv_peak,        // among the rows of `csv` whose `where` column equals `equals`, the one with the largest
                     // `peak`: the mean of its columns `at` (a histogram's mode)
    csv_power_law,   // exponent p of `y` ~ `x`^p, least squares in log-log over the rows with y_min <= y <= y_max
  };
  Kind kind = Kind::json;
  std::string pointer;  // JSON pointer, e.g. /cases/0/rel_error
  bool mean_of_array = false;
  std::string csv;
  std::string column;
  std::string where;
  double equals = 0.0;
  std::string peak;
  std::vector<std::string> at;
  std::string x, y;
  double y_min = 0.0, y_max = 0.0;
};

// A figure of the row: its SVG (embedded in the page) and the CSV of what it plots.
struct Figure {
  std::string svg, csv, caption;
};

struct Row {
  std::string id;      // e.g. fig4.8, sec5.2-B: the kind (fig, sec, eq), the thesis's number, a suffix
  std::string what;    // what the result is, with its section, figure or equation
  std::string thesis;  // the thesis's value or statement
  Band band;
  std::vector<std::string> prepare;  // nvs commands run before `command` (their stdout is not read)
  std::string command;               // the nvs command (without "nvs") whose --json output holds the number
  ValueSource value;
  std::vector<Figure> figures;
  std::string quick;   // for a smaller version than the thesis's: which (shown beside the number)
  std::string note;    // a misprint of the thesis that nvs corrects, or what the number does not cover
  std::string needs;   // what the row needs beyond the build (for --list)
  double seconds = 0;  // expected run time on 2 cores
  int digits = 4;      // significant digits shown
  std::string from;    // rows from long engine runs: the run folder's name under --from
  std::vector<std::string> make;  // ... and the nvs commands that make it ({from} is that folder)
};

std::vector<Row> read_rows(const std::filesystem::path& file);

// Whether `token` (from --only) names the row: its id (fig4.8), its number alone (4.8), or the id or
// number without the row's suffix (6.4 selects sec6.4-R-plate-2x2 and every other sec6.4 row).
bool row_selected(const Row& row, const std::string& token);

}  // namespace nvs::cli::reproduce
