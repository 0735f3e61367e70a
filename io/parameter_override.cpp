#include "parameter_override.hpp"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "input_error.hpp"

namespace gouge::io {
namespace {

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// The statements of a parameter file, as deal.II's parse_input reads them: lines
// trimmed, joined where they end in a backslash, comments from '#' on removed, tabs made
// blanks; with the number of the line each starts on.
std::vector<std::pair<int, std::string>> statements(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  std::istringstream in(text);
  std::string line, joined;
  int number = 0, first = 0;
  while (std::getline(in, line)) {
    ++number;
    if (joined.empty()) first = number;
    line = trimmed(line);
    if (!line.empty() && line.back() == '\\') {
      line.pop_back();
      joined += line;
      continue;
    }
    std::string statement = joined + line;
    joined.clear();
    statement.erase(std::find(statement.begin(), statement.end(), '#'), statement.end());
    std::replace(statement.begin(), statement.end(), '\t', ' ');
    statement = trimmed(statement);
    if (!statement.empty()) out.emplace_back(first, statement);
  }
  if (!joined.empty()) out.emplace_back(first, trimmed(joined));
  return out;
}

// The files `text` includes, read by the rules of read_parameter_file, and theirs in
// turn; `chain` holds the files that include this one (deal.II opens an include's name
// as given, relative to the working folder: so does this).
void check_includes(const std::string& text, const std::string& source_name,
                    std::vector<std::filesystem::path>& chain) {
  for (const auto& [line, statement] : statements(text)) {
    if (!statement.starts_with("include ") && !statement.starts_with("INCLUDE ")) continue;
    const std::string name = trimmed(statement.substr(8));
    const std::string where = source_name + ", line " + std::to_string(line) + ": include " + name;
    if (static_cast<int>(chain.size()) >= max_include_depth)
      throw InputError(where + ": includes nest deeper than " + std::to_string(max_include_depth) + " files");
    std::error_code error;
    const std::filesystem::path file = std::filesystem::weakly_canonical(name, error);
    if (!error && std::find(chain.begin(), chain.end(), file) != chain.end())
      throw InputError(where + ": the file includes itself (a file may include others, each once per chain)");
    std::string included;
    try {
      included = read_parameter_file(name, "included file");
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    chain.push_back(file);
    check_includes(included, name, chain);
    chain.pop_back();
  }
}

}  // namespace

Override parse_override(const std::string& text) {
  if (text.find_first_of("\n\r") != std::string::npos)
    throw InputError("--set '" + text.substr(0, text.find_first_of("\n\r")) +
                     "...': contains a line break; a value must be one line ('Section/Entry name=value')");
  const std::size_t eq = text.find('=');
  const std::size_t slash = text.rfind('/', eq);
  if (eq == std::string::npos || slash == std::string::npos || slash == 0 || slash + 1 >= eq)
    throw InputError("--set '" + text + "': expected 'Section/Entry name=value', e.g. 'Protocol/Shear strain=0.5'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (const std::string& t : texts) out.push_back(parse_override(t));
  return out;
}

void apply_overrides(dealii::ParameterHandler& prm, const std::vector<Override>& overrides) {
  for (const Override& o : overrides) {
    // Written as a parameter file so that deal.II checks it like one.
    std::string body = "set " + o.path.substr(o.path.rfind('/') + 1) + " = " + o.value + "\n";
    std::string sections = o.path.substr(0, o.path.rfind('/'));
    std::string open, close;
    std::size_t start = 0;
    while (start <= sections.size()) {
      const std::size_t slash = sections.find('/', start);
      open += "subsection " + sections.substr(start, slash - start) + "\n";
      close += "end\n";
      if (slash == std::string::npos) break;
      start = slash + 1;
    }
    try {
      std::istringstream in(open + body + close);
      prm.parse_input(in, "--set '" + o.path + "=" + o.value + "'");
    } catch (const std::exception& e) {
      throw InputError(user_message(e));
    }
  }
}

std::string user_message(const std::exception& e) {
  std::string what = e.what();
  const std::string marker = "Additional information:";
  const std::size_t at = what.find(marker);
  if (at != std::string::npos) what = what.substr(at + marker.size());
  const std::size_t stack = what.find("Stacktrace:");
  if (stack != std::string::npos) what = what.substr(0, stack);
  std::string out;
  bool space = false;
  for (char c : what) {
    const bool blank = c == ' ' || c == '\n' || c == '\t';
    if (blank) {
      space = !out.empty();
    } else {
      if (space) out += ' ';
      out += c;
      space = false;
    }
  }
  while (!out.empty() && (out.back() == '-' || out.back() == ' ')) out.pop_back();
  // deal.II writes the largest numbers by name.
  for (const auto& [name, number] : {std::pair<std::string, std::string>{"MAX_DOUBLE", "1.8e308"},
                                     {"MAX_INT", "2147483647"}, {"MIN_INT", "-2147483648"}})
    for (std::size_t at = out.find(name); at != std::string::npos; at = out.find(name, at))
      out.replace(at, name.size(), number);
  return out;
}

std::string read_parameter_file(const std::filesystem::path& path, const std::string& kind) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) throw InputError("cannot read the " + kind + " " + path.string());
  if (!std::filesystem::is_regular_file(status))
    throw InputError("the " + kind + " " + path.string() + " is not a regular file (a device, a pipe or a folder)");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || size > max_parameter_file_bytes)
    throw InputError("the " + kind + " " + path.string() + " is " + std::to_string(size) +
                     " bytes, beyond the " + std::to_string(max_parameter_file_bytes) +
                     " bytes a parameter file may have");
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError("cannot read the " + kind + " " + path.string());
  if (statements(text.str()).empty())
    throw InputError("the " + kind + " " + path.string() +
                     " sets nothing (it is empty or holds comments alone); for the defaults, write them out "
                     "with --print-parameters and give that file");
  return text.str();
}

void parse_parameters(dealii::ParameterHandler& prm, const std::string& text, const std::string& source_name) {
  std::vector<std::filesystem::path> chain;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::weakly_canonical(source_name, error);
  if (!error) chain.push_back(self);
  check_includes(text, source_name, chain);
  try {
    std::istringstream in(text);
    prm.parse_input(in, source_name);
  } catch (const InputError&) {
    throw;
  } catch (const dealii::ExceptionBase& e) {  // it names the file and the line
    throw InputError(user_message(e));
  } catch (const std::exception& e) {
    throw InputError(source_name + ": " + e.what());
  }
}

}  // namespace gouge::io
