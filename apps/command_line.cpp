#include "command_line.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>

namespace gouge::apps {
namespace {

[[noreturn]] void bad_value(const std::string& flag, const std::string& text, const std::string& allowed) {
  throw io::InputError("flag", flag, "'" + text + "'", allowed);
}

std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// "[lo, hi]" (by a stream: GCC 12 warns falsely of overlapping copies in "[" + string).
std::string interval(const std::string& lo, const std::string& hi) {
  std::ostringstream o;
  o << '[' << lo << ", " << hi << ']';
  return o.str();
}

}  // namespace

void add_print_parameters(CommandLine& c, bool& print_parameters) {
  c.options.push_back({"--print-parameters", "", "print every parameter with its default, range and documentation",
                       [&print_parameters](const std::string&) { print_parameters = true; }});
}

void add_set(CommandLine& c, std::vector<std::string>& overrides) {
  c.options.push_back({"--set", "S/E=V", "override entry E of section S (repeatable)",
                       [&overrides](const std::string& v) { overrides.push_back(v); }});
}

void parse_arguments(CommandLine& c, int argc, char** argv) {
  c.text.clear();
  for (int i = 0; i < argc; ++i) {
    if (i > 0) c.text += ' ';
    c.text += argv[i];
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      c.help = true;
      continue;
    }
    if (!a.empty() && a[0] == '-' && a.size() > 1) {
      const Option* option = nullptr;
      for (const Option& o : c.options)
        if (o.flag == a) option = &o;
      if (!option) throw io::InputError("unknown option '" + a + "' (gouge " + c.name + " --help lists them)");
      if (option->placeholder.empty()) {
        option->apply("");
      } else {
        if (i + 1 >= argc) throw io::InputError(a + " needs a value (" + option->placeholder + ")");
        option->apply(argv[++i]);
      }
      continue;
    }
    if (c.positional.empty()) throw io::InputError("unexpected argument '" + a + "'");
    if (c.positionals.size() >= c.max_positionals)
      throw io::InputError(c.max_positionals == 1 ? "more than one " + c.positional + " given ('" +
                                                        c.positionals.front() + "', '" + a + "')"
                                                  : "too many arguments (at most " + std::to_string(c.max_positionals) +
                                                        ": " + c.positional + "; '" + a + "' is one more)");
    c.positionals.push_back(a);
  }
}

std::string usage(const CommandLine& c) {
  std::ostringstream o;
  const std::string command = "gouge " + c.name;
  for (std::size_t k = 0; k < c.synopsis.size(); ++k) {
    const bool continued = !c.synopsis[k].empty() && c.synopsis[k][0] == ' ';  // the line above goes on
    o << (k == 0 ? "usage: " : "       ") << (continued ? std::string(command.size(), ' ') : command)
      << (continued ? "" : " ") << c.synopsis[k] << '\n';
  }
  if (!c.description.empty()) o << c.description << (c.description.back() == '\n' ? "" : "\n");
  std::vector<Option> all = c.options;
  all.push_back({"--help", "", "print this help", {}});
  std::size_t width = 0;
  for (const Option& opt : all)
    width = std::max(width, opt.flag.size() + (opt.placeholder.empty() ? 0 : opt.placeholder.size() + 1));
  for (const Option& opt : all) {
    std::string head = opt.flag + (opt.placeholder.empty() ? "" : " " + opt.placeholder);
    head.resize(width, ' ');
    std::istringstream lines(opt.help);
    std::string line;
    bool first = true;
    while (std::getline(lines, line)) {
      o << "  " << (first ? head : std::string(width, ' ')) << "  " << line << '\n';
      first = false;
    }
    if (first) o << "  " << head << '\n';
  }
  return o.str();
}

double parse_number(const std::string& flag, const std::string& text, double lo, double hi) {
  // strtod, not from_chars: the latter is missing for double in this compiler's library.
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  const bool bounded = lo > std::numeric_limits<double>::lowest() || hi < std::numeric_limits<double>::max();
  const std::string range = interval(number_text(lo), number_text(hi));
  if (text.empty() || end != begin + text.size() || !std::isfinite(v))
    bad_value(flag, text, bounded ? "not a number in " + range : "not a number");
  // Beyond 1.8e308 strtod gave inf above; below 2.2e-308 (and not 0) it flags ERANGE.
  if (errno == ERANGE)
    throw io::InputError("flag", flag, text,
                         "a double cannot hold it (below 2.2e-308 and not 0)" + (bounded ? "; allowed " + range : ""));
  if (!(v >= lo && v <= hi)) throw io::InputError("flag", flag, text, "out of range: allowed " + range);
  return v;
}

long long parse_integer(const std::string& flag, const std::string& text, long long lo, long long hi) {
  long long v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  const bool bounded = lo > std::numeric_limits<long long>::min() || hi < std::numeric_limits<long long>::max();
  const std::string range = interval(std::to_string(lo), std::to_string(hi));
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    bad_value(flag, text, bounded ? "not an integer in " + range : "not an integer");
  if (v < lo || v > hi) throw io::InputError("flag", flag, text, "out of range: allowed " + range);
  return v;
}

std::pair<std::string, std::string> split_pair(const std::string& flag, const std::string& text, char separator,
                                               const std::string& form) {
  const auto at = text.find(separator);
  if (at == std::string::npos) bad_value(flag, text, "must have the form " + form);
  return {text.substr(0, at), text.substr(at + 1)};
}

int run_main(CommandLine& c, int argc, char** argv, const bool& print_requested,
             const std::function<void()>& print_parameters, const std::function<int(const std::string&)>& run,
             std::ostream& out, std::ostream& err) {
  return run_command(
      c.name,
      [&] {
        parse_arguments(c, argc, argv);
        if (c.help) {
          out << usage(c);
          return int{exit_done};
        }
        if (print_requested) {
          print_parameters();
          return int{exit_done};
        }
        if (c.positionals.empty()) throw io::InputError("no " + c.positional + " given (gouge " + c.name + " --help)");
        return run(c.positionals.front());
      },
      err);
}

int run_command(const std::string& name, const std::function<int()>& body, std::ostream& err) {
  try {
    return body();
  } catch (const io::InputError& e) {
    err << "gouge " << name << ": " << e.what() << "\n";
    return exit_bad_input;
  } catch (const StoppedError& e) {
    err << "gouge " << name << ": stopped: " << e.what() << "\n";
    return exit_stopped;
  } catch (const std::exception& e) {
    err << "gouge " << name << ": error: " << e.what() << "\n";
    return exit_failed;
  }
}

}  // namespace gouge::apps
