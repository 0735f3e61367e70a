#include "continuum/profile_fields.hpp"

#include <sstream>

namespace gouge::continuum {
std::optional<Profile> profile_by_name(const std::string_view name) {
  for (const auto& p : profile_table)
    if (p.name == name) return p.id;
  return std::nullopt;
}

std::string profile_table_markdown() {
  std::ostringstream os;
  os << "| name | unit | field |\n|---|---|---|\n";
  for (const auto& p : profile_table)
    os << "| `" << p.name << "` | " << p.unit << " | " << p.meaning << (p.optional ? " (optional on reading)" : "")
       << " |\n";
  return os.str();
}
}  // namespace gouge::continuum
