#include "figures.hpp"

#include <cstdio>
#include <cstdlib>
#include <spawn.h>
#include <sys/wait.h>
#include <vector>

extern char** environ;

namespace nvs {

std::filesystem::path figure_scripts_dir() {
  if (const char* override_dir = std::getenv("NVS_FIGURE_SCRIPTS")) return override_dir;
  return NVS_FIGURE_SCRIPTS_DIR;
}

namespace {

std::string gnuplot_string_assignment(const std::string& name, const std::string& value) {
  std::string escaped;
  for (char c : value) {
    if (c == '\'') escaped += "''";
    else escaped += c;
  }
  return name + "='" + escaped + "'";
}

}  // namespace

bool render_figures(const std::string& script, const std::filesystem::path& dir) {
  return render_figures(script, dir, {});
}

bool render_figures(const std::string& script, const std::filesystem::path& dir,
                    const std::vector<std::pair<std::string, std::string>>& variables) {
  const std::string gnuplot = std::string(NVS_GNUPLOT).empty() || std::string(NVS_GNUPLOT).ends_with("NOTFOUND")
                                  ? std::string("gnuplot")
                                  : std::string(NVS_GNUPLOT);
  const auto script_path = figure_scripts_dir() / (script + ".gp");
  if (!std::filesystem::exists(script_path)) {
    std::fprintf(stderr, "nvs: figure script %s not found; figures not rendered\n", script_path.c_str());
    return false;
  }
  std::string assignment = gnuplot_string_assignment("dir", std::filesystem::absolute(dir).string());
  for (const auto& [name, value] : variables) assignment += "; " + gnuplot_string_assignment(name, value);
  std::string script_text = script_path.string();
  std::vector<char*> argv{const_cast<char*>(gnuplot.c_str()), const_cast<char*>("-e"), assignment.data(),
                          script_text.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, gnuplot.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "nvs: cannot start %s (run scripts/install-deps.sh); figures not rendered\n", gnuplot.c_str());
    return false;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "nvs: gnuplot failed on %s; figures not rendered\n", script_path.c_str());
    return false;
  }
  return true;
}

}  // namespace nvs
