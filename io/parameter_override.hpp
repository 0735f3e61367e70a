#pragma once
// Parameter files through deal.II's ParameterHandler, shared by every command that
// reads one (`gouge dem`, `gouge fe`, `gouge sweep`): overrides of single entries as
// given to --set, applied so that deal.II checks them like a line of the file, and
// deal.II's exception text reduced to the sentence a user needs.
#include <exception>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace gouge::io {

// An override of one entry, "Section/Entry name=value" (nested sections joined by '/').
struct Override {
  std::string path;  // "Protocol/Shear strain"
  std::string value;
};

// Throws io::InputError for text without a section, an entry or '='.
Override parse_override(const std::string& text);
std::vector<Override> parse_overrides(const std::vector<std::string>& texts);

// Sets each entry as the line "set Entry = value" inside its subsections would, so the
// entry's pattern checks the value. Throws io::InputError naming the override.
void apply_overrides(dealii::ParameterHandler& prm, const std::vector<Override>& overrides);

// The "Additional information" of a deal.II exception, on one line, without the
// stack trace; other exceptions' what().
std::string user_message(const std::exception& e);

}  // namespace gouge::io
