#include "cli/reproduce_run.hpp"

#include "common/csv_table.hpp"
#include "common/elapsed.hpp"
#include "common/error.hpp"
#include "common/power_law_fit.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

extern char** environ;

namespace nvs::cli::reproduce {

namespace fs = std::filesystem;

namespace {

// Where the placeholders of a row point, either for running or for showing.
struct Placeholders {
  std::string row, from, scenes;
};

std::string replace_all(std::string text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
  return text;
}

std::string expand(const std::string& text, const Placeholders& p) {
  return replace_all(replace_all(replace_all(text, "{row}", p.row), "{from}", p.from), "{scenes}", p.scenes);
}

Placeholders run_placeholders(const Row& row, const RunPlaces& places) {
  return {(places.out / row.id).string(), places.from ? (*places.from / row.from).string() : "",
          places.scenes.string()};
}

Placeholders shown_placeholders(const Row& row, const RunPlaces& places) {
  return {(fs::path(places.out_shown) / row.id).string(), (fs::path(places.from_shown) / row.from).string(),
          "data/scenes"};
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream stream(text);
  return {std::istream_iterator<std::string>(stream), std::istream_iterator<std::string>()};
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs `nvs ARGS` (this binary), stdout into `stdout_file`, stderr appended to `stderr_file`;
// returns "" when it exited 0, else how it ended ("exited with status 3", "was killed by signal 6").
std::string run_nvs(const std::vector<std::string>& args, const fs::path& stdout_file, const fs::path& stderr_file) {
  std::vector<std::string> argv_text{"nvs"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return "could not start";
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return "was lost (waitpid failed)";
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  if (WEXITSTATUS(status) != 0) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "";
}

CsvTable read_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::string header_line;
  std::getline(in, header_line);
  std::vector<std::string> header;
  std::stringstream fields(header_line);
  for (std::string name; std::getline(fields, name, ',');) header.push_back(name);
  return read_numeric_csv(file, header);
}

int column_of(const CsvTable& table, const std::string& name) {
  const int c = table.column(name);
  if (c < 0) throw InputError(table.source.string() + ": no column '" + name + "'");
  return c;
}

double json_value(const fs::path& stdout_file, const ValueSource& source) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(read_text(stdout_file));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(stdout_file.string() + ": not one JSON object (" + std::string(e.what()) + ")");
  }
  const nlohmann::json::json_pointer pointer(source.pointer);
  if (!document.contains(pointer)) throw InputError(stdout_file.string() + ": no key " + source.pointer);
  const nlohmann::json& value = document.at(pointer);
  if (value.is_number()) return value.get<double>();
  if (source.mean_of_array && value.is_array()) {
    double sum = 0.0;
    int count = 0;
    for (const auto& element : value) {
      if (!element.is_number()) continue;
      sum += element.get<double>();
      ++count;
    }
    if (count > 0) return sum / count;
  }
  throw InputError(stdout_file.string() + ": " + source.pointer + " is not a number" +
                   (source.mean_of_array ? " nor an array holding numbers" : ""));
}

double csv_value(const fs::path& file, const ValueSource& source) {
  const CsvTable table = read_csv(file);
  if (table.rows.empty()) throw InputError(file.string() + ": no data rows");
  switch (source.kind) {
    case ValueSource::Kind::csv_last:
      return table.rows.back()[static_cast<std::size_t>(column_of(table, source.column))];
    case ValueSource::Kind::csv_peak: {
      const auto where = static_cast<std::size_t>(column_of(table, source.where));
      const auto peak = static_cast<std::size_t>(column_of(table, source.peak));
      const std::vector<double>* best = nullptr;
      for (const auto& row : table.rows) {
        if (row[where] == source.equals && (!best || row[peak] > (*best)[peak])) best = &row;
      }
      if (!best) throw InputError(file.string() + ": no row with " + source.where + " = " + std::to_string(source.equals));
      double sum = 0.0;
      for (const auto& name : source.at) sum += (*best)[static_cast<std::size_t>(column_of(table, name))];
      return sum / static_cast<double>(source.at.size());
    }
    case ValueSource::Kind::csv_power_law: {
      const auto x = static_cast<std::size_t>(column_of(table, source.x));
      const auto y = static_cast<std::size_t>(column_of(table, source.y));
      std::vector<double> xs, ys, sigmas;
      for (const auto& row : table.rows) {
        if (row[y] < source.y_min || row[y] > source.y_max || !(row[x] > 0.0)) continue;
        xs.push_back(row[x]);
        ys.push_back(row[y]);
        sigmas.push_back(row[y]);  // equal weights in log y
      }
      if (xs.size() < 3) throw InputError(file.string() + ": fewer than 3 rows with " + source.y + " in the fit range");
      return fit_power_law(xs, ys, sigmas, 0.95).exponent;
    }
    case ValueSource::Kind::json:
      break;
  }
  throw InputError("a json value is not read from a CSV file");
}

// Copies `file` into `folder` unless it is there already; returns its path there.
fs::path into_folder(const fs::path& file, const fs::path& folder) {
  const fs::path target = folder / file.filename();
  if (fs::weakly_canonical(file) != fs::weakly_canonical(target)) {
    fs::copy_file(file, target, fs::copy_options::overwrite_existing);
  }
  return target;
}

}  // namespace

bool within(const Band& band, double value) {
  return std::isfinite(value) && (!band.min || value >= *band.min) && (!band.max || value <= *band.max);
}

std::string shown_command(const Row& row, const RunPlaces& places) {
  const Placeholders shown = shown_placeholders(row, places);
  std::string text;
  auto add = [&text](const std::string& command) { text += (text.empty() ? "nvs " : " && nvs ") + command; };
  if (!row.make.empty()) {
    for (const auto& command : row.make) add(expand(command, shown));
    add("reproduce --out " + places.out_shown + " --from " + places.from_shown + " --only " + row.id);
    return text;
  }
  for (const auto& command : row.prepare) add(expand(command, shown));
  add(expand(row.command, shown));
  return text;
}

RowResult run_row(const Row& row, const RunPlaces& places) {
  RowResult result;
  result.command = shown_command(row, places);
  const Placeholders paths = run_placeholders(row, places);
  if (!row.from.empty()) {
    if (!places.from) {
      result.status = "needs-run";
      result.problem = "needs its run folder: make it with the command, then pass --from";
      return result;
    }
    if (!fs::is_directory(paths.from)) {
      result.status = "needs-run";
      result.problem = "no run folder " + (fs::path(places.from_shown) / row.from).string();
      return result;
    }
  }
  const fs::path folder = paths.row;
  fs::create_directories(folder);
  const fs::path stdout_file = folder / "stdout.json", stderr_file = folder / "stderr.txt";
  fs::remove(stderr_file);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> commands = row.prepare;
  if (!row.command.empty()) commands.push_back(row.command);
  for (const auto& command : commands) {
    const std::string failure = run_nvs(words(expand(command, paths)), stdout_file, stderr_file);
    if (!failure.empty()) {
      result.seconds = seconds_since(start);
      result.status = "short";
      result.problem = "nvs " + expand(command, shown_placeholders(row, places)) + " " + failure +
                       " (its messages: " + row.id + "/stderr.txt)";
      return result;
    }
  }
  result.seconds = seconds_since(start);
  try {
    result.value = row.value.kind == ValueSource::Kind::json ? json_value(stdout_file, row.value)
                                                             : csv_value(expand(row.value.csv, paths), row.value);
  } catch (const InputError& e) {
    result.status = "short";
    result.problem = std::string("no number: ") + e.what();
    return result;
  }
  result.status = within(row.band, *result.value) ? "pass" : "short";
  for (const auto& figure : row.figures) {
    const fs::path svg = expand(figure.svg, paths), csv = expand(figure.csv, paths);
    if (!fs::is_regular_file(svg) || !fs::is_regular_file(csv)) continue;  // gnuplot missing, or figures off
    result.figures.push_back({fs::relative(into_folder(svg, folder), places.out).string(),
                              fs::relative(into_folder(csv, folder), places.out).string(), figure.caption});
  }
  return result;
}

}  // namespace nvs::cli::reproduce
