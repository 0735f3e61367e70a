// A generated section of a Markdown document: the lines between a begin and
// an end marker (HTML comments, invisible when rendered). Shared by the test
// that checks a section and the program that rewrites it.
#pragma once

#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace gouge::testing {
struct DocSection {
  std::string begin, end;  // marker lines, without '\n'
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text between the line `begin` and the line `end`; nullopt without both.
inline std::optional<std::string> section_of(const std::string& document, const DocSection& s) {
  const auto b = document.find(s.begin + "\n");
  if (b == std::string::npos) return std::nullopt;
  const auto from = b + s.begin.size() + 1;
  const auto e = document.find(s.end + "\n", from);
  if (e == std::string::npos) return std::nullopt;
  return document.substr(from, e - from);
}

// The document with the section's text replaced; nullopt without both markers.
inline std::optional<std::string> with_section(const std::string& document, const DocSection& s,
                                               const std::string& text) {
  const auto old = section_of(document, s);
  if (!old) return std::nullopt;
  const auto from = document.find(s.begin + "\n") + s.begin.size() + 1;
  return document.substr(0, from) + text + document.substr(from + old->size());
}

// docs/data-format-fe.md, group `profiles`.
inline const DocSection profile_table_section = {
    "<!-- profiles table: generated from continuum/profile_fields.hpp by print_fe_profile_table -->",
    "<!-- end of profiles table -->"};
}  // namespace gouge::testing
