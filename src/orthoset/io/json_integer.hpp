// A JSON integer read without wrapping: nlohmann::json's get<int>() (or get<std::int64_t>() of an integer
// stored unsigned) silently wraps a value beyond the target type, so 4294967307 would read as 11. The
// readers take the value from here and check its range themselves, naming the file.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

namespace orthoset {

/// `j`'s value when it is a JSON integer that fits a long long; nullopt for any other value (a float, a
/// string, an integer beyond the range).
inline std::optional<long long> json_integer(const nlohmann::json& j) {
  if (!j.is_number_integer()) return std::nullopt;
  if (j.is_number_unsigned() &&
      j.get<unsigned long long>() > static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
    return std::nullopt;
  return j.get<long long>();
}

}  // namespace orthoset
