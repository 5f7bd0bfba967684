// Names of enumerators, one table per enum, read by the CLI (its choices),
// the Python module (its keyword values) and the certificate (its
// strings): the one place each name is spelled.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cutfold {

template <class E>
using NameTable = std::vector<std::pair<E, const char*>>;

// The enumerator spelled `name` in `table`, or nothing.
template <class E>
std::optional<E> parse_name(const NameTable<E>& table, std::string_view name) {
  for (const auto& [value, spelled] : table)
    if (name == spelled) return value;
  return std::nullopt;
}

// How `table` spells `value` ("" when it is not in the table).
template <class E>
const char* name_in(const NameTable<E>& table, E value) {
  for (const auto& [v, spelled] : table)
    if (v == value) return spelled;
  return "";
}

// Every name of `table`, in its order.
template <class E>
std::vector<std::string> names_of(const NameTable<E>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.second);
  return out;
}

}  // namespace cutfold
