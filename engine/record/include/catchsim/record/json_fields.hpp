#pragma once
/// Reading fields of JSON that came from a file (a replay, results.jsonl) without trusting its
/// shape: a missing field or one of another type gives the fallback, never an exception or UB.

#include <nlohmann/json.hpp>

#include <string>

namespace catchsim::json_fields {

inline const nlohmann::json* field(const nlohmann::json& o, const char* key) {
  if (!o.is_object()) return nullptr;
  const auto it = o.find(key);
  return it == o.end() ? nullptr : &*it;
}
inline double number(const nlohmann::json& o, const char* key, double fallback) {
  const nlohmann::json* f = field(o, key);
  return f != nullptr && f->is_number() ? f->get<double>() : fallback;
}
inline long long integer(const nlohmann::json& o, const char* key, long long fallback) {
  const nlohmann::json* f = field(o, key);
  return f != nullptr && f->is_number_integer() ? f->get<long long>() : fallback;
}
inline std::string string(const nlohmann::json& o, const char* key, const std::string& fallback) {
  const nlohmann::json* f = field(o, key);
  return f != nullptr && f->is_string() ? f->get<std::string>() : fallback;
}
inline bool boolean(const nlohmann::json& o, const char* key, bool fallback) {
  const nlohmann::json* f = field(o, key);
  return f != nullptr && f->is_boolean() ? f->get<bool>() : fallback;
}
/// The object at `key`, or an empty object.
inline const nlohmann::json& object(const nlohmann::json& o, const char* key) {
  static const nlohmann::json empty = nlohmann::json::object();
  const nlohmann::json* f = field(o, key);
  return f != nullptr && f->is_object() ? *f : empty;
}
/// Element i of the array at `key` as a number, or the fallback.
inline double element(const nlohmann::json& o, const char* key, std::size_t i, double fallback) {
  const nlohmann::json* f = field(o, key);
  return f != nullptr && f->is_array() && i < f->size() && (*f)[i].is_number() ? (*f)[i].get<double>() : fallback;
}

}  // namespace catchsim::json_fields
