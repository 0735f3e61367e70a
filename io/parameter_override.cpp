#include "parameter_override.hpp"

#include <deal.II/base/parameter_handler.h>

#include <sstream>

#include "input_error.hpp"

namespace gouge::io {

Override parse_override(const std::string& text) {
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
  return out;
}

}  // namespace gouge::io
