// Parses the embedded protocol tables once. A table that fails to parse (only possible if the
// shipped JSON is edited into something invalid) leaves the maps empty; the callers then fall
// back to texts that name the raw number, and tests/core/link/protocol_tables_test.cpp fails.
#include "protocol_tables.hpp"

#include <nlohmann/json.hpp>

namespace pickline::link::detail {

namespace {

DobotTables parse_dobot() {
  DobotTables t;
  const auto j = nlohmann::json::parse(kDobotTablesJson, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return t;
  try {
    for (const auto& m : j.at("robot_modes")) {
      const auto mode = m.at("mode").get<long long>();
      t.mode_names[mode] = m.at("name").get<std::string>();
      t.mode_texts[mode] = m.at("text").get<std::string>();
    }
    for (const auto& e : j.at("error_ids"))
      t.error_ids[e.at("id").get<int>()] = e.at("text").get<std::string>();
    for (const auto& f : j.at("error_id_families"))
      t.families[f.at("base").get<int>()] = f.at("text").get<std::string>();
    for (const auto& a : j.at("controller_alarms"))
      t.controller_alarms[a.at("id").get<int>()] = a.at("text").get<std::string>();
    t.loaded = true;
  } catch (const nlohmann::json::exception&) {
    return DobotTables{};
  }
  return t;
}

std::map<int, std::string> parse_epson() {
  std::map<int, std::string> out;
  const auto j = nlohmann::json::parse(kEpsonErrorsJson, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return out;
  try {
    for (const auto& c : j.at("codes")) out[c.at("code").get<int>()] = c.at("text").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    return {};
  }
  return out;
}

}  // namespace

const DobotTables& dobot_tables() {
  static const DobotTables tables = parse_dobot();
  return tables;
}

const std::map<int, std::string>& epson_remote_errors() {
  static const std::map<int, std::string> table = parse_epson();
  return table;
}

}  // namespace pickline::link::detail
