// Output files are written to a temporary file beside the target and renamed over it, so a reader
// (or a crash) never sees a half-written table and nothing already written is lost on failure.
#pragma once

#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace nvs {

void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Pretty-printed JSON with a trailing newline.
void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& value);

// Creates the directory (and parents); InputError naming the path if that is impossible.
void ensure_directory(const std::filesystem::path& path, std::string_view option);

}  // namespace nvs
