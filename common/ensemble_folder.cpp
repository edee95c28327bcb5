// ensemble.json of a raw-record folder, read back with its checks (ensemble_folder.hpp).
#include "common/ensemble_folder.hpp"

#include <charconv>
#include <fstream>

namespace nvs {

nlohmann::json read_ensemble_json(const std::filesystem::path& dir) {
  const auto file = dir / "ensemble.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open (is " + dir.string() + " an ensemble folder?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
}

std::map<std::uint64_t, std::string> failures_of(const nlohmann::json& description, const std::filesystem::path& file) {
  std::map<std::uint64_t, std::string> failures;
  const auto listed = description.find("failures");
  if (listed == description.end()) return failures;
  if (!listed->is_object()) throw InputError(file.string() + ": failures: not an object of realisation: reason");
  for (const auto& item : listed->items()) {
    const std::string& key = item.key();
    const nlohmann::json& reason = item.value();
    std::uint64_t index = 0;
    const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), index);
    if (ec != std::errc() || end != key.data() + key.size()) {
      throw InputError(file.string() + ": failures: '" + key + "' is not a realisation number");
    }
    if (!reason.is_string()) throw InputError(file.string() + ": failures: realisation " + key + ": the reason is not a string");
    failures[index] = reason.get<std::string>();
  }
  return failures;
}

}  // namespace nvs
