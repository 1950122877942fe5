// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reading members of untrusted JSON (manifests, provenance files) without nlohmann's
// type_error escaping as an internal error: `json::value(key, fallback)` throws when the member
// exists with another type (`"format": 1`), which a damaged or edited file can always contain.
#pragma once

#include <nlohmann/json.hpp>

namespace topomorph::storage {

/// Member `key` of `j` as a T, or `fallback` when `j` is no object, lacks the member, or holds it
/// with another type. For header and identity checks, which then reject the file by name.
template <typename T>
[[nodiscard]] T member_or(const nlohmann::json& j, const char* key, T fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  try {
    return it->template get<T>();
  } catch (const nlohmann::json::exception&) {
    return fallback;
  }
}

}  // namespace topomorph::storage
