#include "cli/reproduce_rows.hpp"

#include "common/error.hpp"

#include <toml++/toml.h>

#include <set>

namespace nvs::cli::reproduce {

namespace {

// One TOML table of a row: hands out its values by key with type checks and, at the end, rejects
// every key it was not asked for.
class TableReader {
 public:
  // `file` names the rows table in messages, `row` the row ("row 'ID': "; empty before the id is read).
  TableReader(const toml::table& table, std::string file, std::string row)
      : table_(table), file_(std::move(file)), row_(std::move(row)) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& reason) const {
    const auto line = node ? node->source().begin.line : table_.source().begin.line;
    throw InputError(file_ + ":" + std::to_string(line) + ": " + row_ + "key '" + key + "': " + reason);
  }

  bool has(const std::string& key) const { return table_.get(key) != nullptr; }

  std::string text(const std::string& key, std::optional<std::string> fallback) {
    seen_.insert(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      if (!fallback) fail(nullptr, key, "missing (a string is required)");
      return *fallback;
    }
    if (!node->is_string()) fail(node, key, "expected a string");
    return *node->value<std::string>();
  }

  std::optional<double> number(const std::string& key, bool required) {
    seen_.insert(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      if (required) fail(nullptr, key, "missing (a number is required)");
      return std::nullopt;
    }
    if (!node->is_number()) fail(node, key, "expected a number");
    return *node->value<double>();
  }

  std::vector<std::string> texts(const std::string& key) {
    seen_.insert(key);
    std::vector<std::string> out;
    const toml::node* node = table_.get(key);
    if (!node) return out;
    const toml::array* array = node->as_array();
    if (!array) fail(node, key, "expected an array of strings");
    for (const toml::node& element : *array) {
      if (!element.is_string()) fail(&element, key, "expected an array of strings");
      out.push_back(*element.value<std::string>());
    }
    return out;
  }

  const toml::table& table(const std::string& key) {
    seen_.insert(key);
    const toml::node* node = table_.get(key);
    if (!node) fail(nullptr, key, "missing (a table is required)");
    if (!node->is_table()) fail(node, key, "expected a table");
    return *node->as_table();
  }

  const toml::array* tables(const std::string& key) {
    seen_.insert(key);
    const toml::node* node = table_.get(key);
    if (!node) return nullptr;
    const toml::array* array = node->as_array();
    if (!array || !array->is_array_of_tables()) fail(node, key, "expected an array of tables");
    return array;
  }

  void reject_unknown(const std::string& prefix) const {
    for (const auto& [key, node] : table_) {
      const std::string name(key.str());
      if (!seen_.count(name)) fail(&node, prefix + name, "unknown key");
    }
  }

  TableReader nested(const toml::table& table) const { return {table, file_, row_}; }

 private:
  const toml::table& table_;
  std::string file_, row_;
  std::set<std::string> seen_;
};

ValueSource read_value(TableReader reader) {
  ValueSource value;
  if (reader.has("json")) {
    value.kind = ValueSource::Kind::json;
    value.pointer = reader.text("json", std::nullopt);
    if (value.pointer.empty() || value.pointer.front() != '/') {
      reader.fail(nullptr, "value.json", "'" + value.pointer + "': a JSON pointer starts with '/'");
    }
    const std::string reduce = reader.text("reduce", "");
    if (!reduce.empty() && reduce != "mean") reader.fail(nullptr, "value.reduce", "'" + reduce + "': must be mean");
    value.mean_of_array = reduce == "mean";
  } else {
    value.csv = reader.text("csv", std::nullopt);
    if (reader.has("column")) {
      value.kind = ValueSource::Kind::csv_last;
      value.column = reader.text("column", std::nullopt);
    } else if (reader.has("peak")) {
      value.kind = ValueSource::Kind::csv_peak;
      value.where = reader.text("where", std::nullopt);
      value.equals = *reader.number("equals", true);
      value.peak = reader.text("peak", std::nullopt);
      value.at = reader.texts("at");
      if (value.at.empty()) reader.fail(nullptr, "value.at", "missing (the columns averaged at the peak)");
    } else if (reader.has("x")) {
      value.kind = ValueSource::Kind::csv_power_law;
      value.x = reader.text("x", std::nullopt);
      value.y = reader.text("y", std::nullopt);
      value.y_min = *reader.number("y_min", true);
      value.y_max = *reader.number("y_max", true);
      if (!(value.y_min > 0.0 && value.y_max > value.y_min)) {
        reader.fail(nullptr, "value.y_max", "need 0 < y_min < y_max");
      }
    } else {
      reader.fail(nullptr, "value", "a csv value needs column (last row), peak (a histogram's mode) or x (a power law)");
    }
  }
  reader.reject_unknown("value.");
  return value;
}

Row read_row(const toml::table& table, const std::string& file) {
  Row row;
  row.id = TableReader(table, file, "").text("id", std::nullopt);
  TableReader named(table, file, "row '" + row.id + "': ");
  named.text("id", std::nullopt);
  row.what = named.text("what", std::nullopt);
  row.thesis = named.text("thesis", std::nullopt);
  {
    TableReader band = named.nested(named.table("band"));
    row.band.min = band.number("min", false);
    row.band.max = band.number("max", false);
    row.band.source = band.text("source", std::nullopt);
    if (!row.band.min && !row.band.max) band.fail(nullptr, "band", "needs min, max or both");
    if (row.band.min && row.band.max && *row.band.min > *row.band.max) band.fail(nullptr, "band", "min above max");
    band.reject_unknown("band.");
  }
  row.prepare = named.texts("prepare");
  row.from = named.text("from", "");
  row.make = named.texts("make");
  if (row.from.empty() != row.make.empty()) named.fail(nullptr, row.from.empty() ? "from" : "make", "from and make go together");
  row.command = named.text("command", row.from.empty() ? std::nullopt : std::optional<std::string>(""));
  row.value = read_value(named.nested(named.table("value")));
  if (row.value.kind == ValueSource::Kind::json && row.command.empty()) {
    named.fail(nullptr, "command", "a json value needs a command to print it");
  }
  if (const toml::array* figures = named.tables("figures")) {
    for (const toml::node& node : *figures) {
      TableReader figure = named.nested(*node.as_table());
      row.figures.push_back({figure.text("svg", std::nullopt), figure.text("csv", std::nullopt),
                             figure.text("caption", std::nullopt)});
      figure.reject_unknown("figures.");
    }
  }
  row.quick = named.text("quick", "");
  row.note = named.text("note", "");
  row.needs = named.text("needs", "the build");
  const auto seconds = named.number("seconds", true);
  if (*seconds < 0.0) named.fail(table.get("seconds"), "seconds", "must be non-negative");
  row.seconds = *seconds;
  if (const auto digits = named.number("digits", false)) {
    if (*digits < 1.0 || *digits > 17.0 || *digits != static_cast<int>(*digits)) {
      named.fail(table.get("digits"), "digits", "must be a whole number from 1 to 17");
    }
    row.digits = static_cast<int>(*digits);
  }
  named.reject_unknown("");
  return row;
}

// The id without its suffix: "sec6.4-R-plate-2x2" -> "sec6.4".
std::string id_stem(const std::string& id) { return id.substr(0, id.find('-')); }

// The id without its kind: "fig4.8" -> "4.8".
std::string without_kind(const std::string& id) {
  for (const char* kind : {"fig", "sec", "eq"}) {
    const std::string prefix(kind);
    if (id.starts_with(prefix)) return id.substr(prefix.size());
  }
  return id;
}

}  // namespace

std::vector<Row> read_rows(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw InputError("--rows " + file.string() + ": no such file");
  toml::table document;
  try {
    document = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  TableReader top(document, file.string(), "");
  const toml::array* tables = top.tables("row");
  if (!tables || tables->empty()) top.fail(nullptr, "row", "no [[row]] tables");
  top.reject_unknown("");
  std::vector<Row> rows;
  std::set<std::string> ids;
  for (const toml::node& node : *tables) {
    rows.push_back(read_row(*node.as_table(), file.string()));
    if (!ids.insert(rows.back().id).second) {
      throw InputError(file.string() + ":" + std::to_string(node.source().begin.line) + ": row id '" + rows.back().id +
                       "' appears twice");
    }
  }
  return rows;
}

bool row_selected(const Row& row, const std::string& token) {
  const std::string stem = id_stem(row.id);
  return token == row.id || token == stem || token == without_kind(row.id) || token == without_kind(stem);
}

}  // namespace nvs::cli::reproduce
