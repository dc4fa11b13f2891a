// Internal: reading JSON files with errors that name file and field.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "rdogm/radarscenes/format_error.hpp"

namespace rdogm::radarscenes::json_util {

inline nlohmann::ordered_json readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::ordered_json::parse(buffer.str());
  } catch (const nlohmann::json::exception& e) {
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    throw FormatError(path, "invalid JSON (" + msg + ")");
  }
}

inline const nlohmann::ordered_json& member(const nlohmann::ordered_json& obj,
                                            const std::string& key, const std::string& file,
                                            const std::string& where) {
  if (!obj.is_object()) throw FormatError(file, where + " is not a JSON object");
  const auto it = obj.find(key);
  if (it == obj.end()) throw FormatError(file, where + " has no field '" + key + "'");
  return *it;
}

inline double number(const nlohmann::ordered_json& obj, const std::string& key,
                     const std::string& file, const std::string& where) {
  const auto& v = member(obj, key, file, where);
  if (!v.is_number()) throw FormatError(file, where + " field '" + key + "' is not a number");
  return v.get<double>();
}

inline std::int64_t integer(const nlohmann::ordered_json& obj, const std::string& key,
                            const std::string& file, const std::string& where) {
  const auto& v = member(obj, key, file, where);
  if (!v.is_number_integer()) {
    throw FormatError(file, where + " field '" + key + "' is not an integer");
  }
  return v.get<std::int64_t>();
}

}  // namespace rdogm::radarscenes::json_util
