#pragma once
// Parameter files through deal.II's ParameterHandler, shared by every command that
// reads one (`gouge dem`, `gouge fe`, `gouge sweep`): overrides of single entries as
// given to --set, applied so that deal.II checks them like a line of the file, and
// deal.II's exception text reduced to the sentence a user needs.
#include <cstddef>
#include <exception>
#include <filesystem>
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

// Throws io::InputError for text without a section, an entry or '=', and for a value
// with a line break (a newline or carriage return would make it several lines of the
// parameter file, each read as a statement).
Override parse_override(const std::string& text);
std::vector<Override> parse_overrides(const std::vector<std::string>& texts);

// Sets each entry as the line "set Entry = value" inside its subsections would, so the
// entry's pattern checks the value. Throws io::InputError naming the override.
void apply_overrides(dealii::ParameterHandler& prm, const std::vector<Override>& overrides);

// The "Additional information" of a deal.II exception, on one line, without the
// stack trace, with deal.II's MAX_DOUBLE and MAX_INT as numbers; other exceptions' what().
std::string user_message(const std::exception& e);

// What any parameter file (a scene, a sweep, an FE scene, and each file they include)
// may be: a regular file (not /dev/zero, a pipe or a folder) of at most this size, that
// sets something (an empty file or one of comments alone is refused: it is more likely
// a wrong file than a wish for the defaults, which --print-parameters writes out), with
// `include` nested at most this deep and never including itself.
inline constexpr std::size_t max_parameter_file_bytes = 1 << 20;
inline constexpr int max_include_depth = 16;

// The text of the parameter file `path`; `kind` names it in errors ("scene file").
// Throws io::InputError (exit 2) for a file that breaks the rules above.
std::string read_parameter_file(const std::filesystem::path& path, const std::string& kind);

// Parses `text` into `prm` as deal.II does, after checking its `include` lines by the
// rules above. Every error, deal.II's or an entry's action's, is an io::InputError
// naming `source_name`.
void parse_parameters(dealii::ParameterHandler& prm, const std::string& text, const std::string& source_name);

}  // namespace gouge::io
