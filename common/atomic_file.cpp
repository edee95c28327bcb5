#include "atomic_file.hpp"

#include "error.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

namespace nvs {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  // pid and a per-process counter: concurrent writers, threads included, never share a temporary.
  static std::atomic<unsigned long> writes{0};
  const std::filesystem::path temporary = path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid())) +
                                          "." + std::to_string(writes.fetch_add(1));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write " + temporary.string() + ": " + std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::filesystem::remove(temporary);
      throw InputError("write failed for " + temporary.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw InputError("cannot rename " + temporary.string() + " to " + path.string() + ": " + ec.message());
  }
}

void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, value.dump(2) + "\n");
}

void ensure_directory(const std::filesystem::path& path, std::string_view option) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path)) {
    throw InputError(std::string(option) + " " + path.string() + ": cannot create directory" +
                     (ec ? ": " + ec.message() : std::string()));
  }
}

}  // namespace nvs
