// The names of an enumeration's values, written once as a table that serves both directions: the
// printer (ToString) and the parser of files and options, so that the two cannot drift apart.
//
//   inline constexpr EnumNames<Color, 2> kColorNames{{{Color::kRed, "red"}, {Color::kBlue, "blue"}}};
//   const char* ToString(Color c) { return kColorNames.Name(c); }
//   std::optional<Color> c = kColorNames.Find("blue");   kColorNames.List() == "red, blue"
#ifndef WG2_OBSERVER_ENUM_NAMES_H_
#define WG2_OBSERVER_ENUM_NAMES_H_

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace wg2 {

template <typename Enum, std::size_t N>
struct EnumNames {
  std::array<std::pair<Enum, const char*>, N> entries;

  // "?" for a value missing from the table.
  constexpr const char* Name(Enum value) const {
    for (const auto& [entry, name] : entries) {
      if (entry == value) return name;
    }
    return "?";
  }
  std::optional<Enum> Find(std::string_view name) const {
    for (const auto& [entry, entry_name] : entries) {
      if (name == entry_name) return entry;
    }
    return std::nullopt;
  }
  // The names in table order, ", "-separated (for messages).
  std::string List() const {
    std::string out;
    for (const auto& entry : entries) out += (out.empty() ? "" : ", ") + std::string(entry.second);
    return out;
  }
};

}  // namespace wg2

#endif  // WG2_OBSERVER_ENUM_NAMES_H_
