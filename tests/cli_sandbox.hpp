// Running the `nvs` binary (NVS_BINARY) from tests: a fresh temporary folder per test, removed at
// scope exit, in which `nvs ARGS` runs with stdout and stderr captured, figures switched off
// (NVS_FIGURE_SCRIPTS points at a folder without scripts) unless asked for, and small helpers to
// check exit statuses, messages and CSV output.
#pragma once

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace nvs::test {

namespace fs = std::filesystem;

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Single-quoted for /bin/sh (the temp paths hold no quote).
inline std::string quoted(const fs::path& path) {
  std::string text(1, '\'');
  text.append(path.string()).push_back('\'');
  return text;
}

struct Outcome {
  int status = -1;
  std::string out, err;
};

// A fresh folder under the system temp dir, removed at scope exit, in which `nvs` is run.
struct Sandbox {
  fs::path dir;
  int calls = 0;
  Sandbox() {
    std::random_device device;
    dir = fs::temp_directory_path() / ("nvs-cli-" + std::to_string(device()) + "-" + std::to_string(device()));
    fs::create_directories(dir / "no-figures");
  }
  ~Sandbox() { fs::remove_all(dir); }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }

  // Runs `nvs ARGS`, capturing stdout and stderr in files.
  Outcome nvs(const std::string& args, bool figures = false) {
    const std::string tag = std::to_string(++calls);
    const fs::path out = dir / ("stdout-" + tag), err = dir / ("stderr-" + tag);
    const std::string scripts = figures ? "" : "NVS_FIGURE_SCRIPTS=" + quoted(dir / "no-figures") + " ";
    const std::string command = scripts + quoted(NVS_BINARY) + " " + args + " >" + quoted(out) + " 2>" + quoted(err);
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = read_text(out);
    outcome.err = read_text(err);
    return outcome;
  }
};

// Exit status 2 and every one of `names` in the message on stderr.
inline void require_input_error(const Outcome& outcome, const std::vector<std::string>& names) {
  INFO("stderr: " << outcome.err);
  REQUIRE(outcome.status == 2);
  for (const auto& name : names) {
    INFO("expected in the message: " << name);
    CHECK(outcome.err.find(name) != std::string::npos);
  }
}

inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace nvs::test
