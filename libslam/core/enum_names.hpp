#pragma once
// Enum-valued settings: each enum lists its names once (a specialisation of EnumNames next
// to the enum), is parsed at the edge (configuration loading, command-line options) with
// the allowed names in the error, and is written back by name (config.yaml, reports).
#include <string>
#include <utility>
#include <vector>

namespace slam {

/// Specialise with `static const std::vector<std::pair<E, const char*>>& list()`.
template <class E>
struct EnumNames;

template <class E>
const char* enum_name(E value) {
  for (const auto& [e, name] : EnumNames<E>::list())
    if (e == value) return name;
  return "?";
}

/// False (and *out untouched) if `name` is none of the enum's names.
template <class E>
bool parse_enum(const std::string& name, E* out) {
  for (const auto& [e, n] : EnumNames<E>::list())
    if (name == n) {
      *out = e;
      return true;
    }
  return false;
}

/// "a, b, c": for error messages and help texts.
template <class E>
std::string enum_choices(const char* separator = ", ") {
  std::string s;
  for (const auto& [e, n] : EnumNames<E>::list())
    s += (s.empty() ? "" : separator) + std::string(n);
  return s;
}

}  // namespace slam
