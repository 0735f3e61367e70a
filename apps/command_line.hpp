#pragma once
// The one way the `gouge` commands read their arguments: each command declares its
// options once (name, value placeholder, help, what to do with the value), and
// parse_arguments() handles the rest the same way for all of them: `--help`, unknown
// options, missing values, positional arguments. Numbers are parsed strictly (the
// whole text must be the number, within its range). Every error is an io::InputError
// naming the flag, the value and what is allowed; run_command() turns errors into the
// exit codes below, the same for every command.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "io/input_error.hpp"

namespace gouge::apps {

// Exit codes of every command.
enum ExitCode : int {
  exit_done = 0,       // finished (or stopped on request, resumable)
  exit_failed = 1,     // anything else: an I/O failure, a bug
  exit_bad_input = 2,  // bad arguments, parameters or input files; nothing was run
  exit_stopped = 3,    // the run went unstable or could not converge; its last good state is kept
};

// A run that stopped because its numerics failed (a DEM instability, an FE load step
// that did not converge): exit_stopped.
class StoppedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Option {
  std::string flag;                                     // "--output"
  std::string placeholder;                              // "DIR"; empty for a switch
  std::string help;                                     // may span lines ('\n'), indented in the usage
  std::function<void(const std::string& value)> apply;  // a switch gets ""
};

struct CommandLine {
  std::string name;                   // "dem": errors read "gouge dem: ..."
  std::vector<std::string> synopsis;  // usage lines after "usage: gouge NAME "; a line
                                      // that starts with a blank continues the one above
  std::string description;            // a paragraph after the usage lines
  std::vector<Option> options;
  std::string positional;                // "SCENE.prm"; empty: none accepted
  std::vector<std::string> positionals;  // filled by parse_arguments
  std::size_t max_positionals = 1;       // more than one: `positional` names them all ("RUN.h5 [FIELDS.h5 ...]")
  bool help = false;                     // --help / -h was given
  std::string text;                      // the whole command line, for the record
};

// Adds the options every command with a parameter file has.
void add_print_parameters(CommandLine& c, bool& print_parameters);
// --set 'Section/Entry=value' (repeatable), kept as given; io/parameter_override.hpp
// parses and applies them.
void add_set(CommandLine& c, std::vector<std::string>& overrides);

// Parses argv (argv[0] is the command's name). Throws io::InputError.
void parse_arguments(CommandLine& c, int argc, char** argv);
std::string usage(const CommandLine& c);

// Strict numbers: the whole text is the number, finite, in [lo, hi] (the type's whole
// range: unbounded). `flag` names the input in the error ("--threads", "--grid NX"),
// which reads "--threads 'two': not an integer in [1, 256]" or "--threads 0: out of
// range: allowed [1, 256]".
double parse_number(const std::string& flag, const std::string& text, double lo, double hi);
long long parse_integer(const std::string& flag, const std::string& text, long long lo, long long hi);
// "A:B" or "NXxNY": the two parts around `separator`; `form` explains the expected shape.
std::pair<std::string, std::string> split_pair(const std::string& flag, const std::string& text, char separator,
                                               const std::string& form);

// The shape of every command's main: parse argv, answer --help (usage on `out`) and
// --print-parameters (`print_parameters`, when `print_requested` was set by the option
// of add_print_parameters), refuse a missing positional argument by name, then `run`
// it; all inside run_command.
int run_main(CommandLine& c, int argc, char** argv, const bool& print_requested,
             const std::function<void()>& print_parameters, const std::function<int(const std::string&)>& run,
             std::ostream& out, std::ostream& err);

// Reads an input file of a command by its role on the command line (RUN.h5, FIELDS.h5,
// FE.h5): an absent, unreadable or malformed file is bad input (exit_bad_input) whose
// message starts with the role and the path, whatever the reader threw.
template <class Reader>
auto read_input(const std::string& role, const std::string& path, const Reader& reader) -> decltype(reader(path)) {
  if (!std::filesystem::is_regular_file(path))
    throw io::InputError("file", role, path, "an existing file (" + path + " is absent or not a file)");
  try {
    return reader(path);
  } catch (const std::exception& e) {
    // A reader's message that names the file already reads "PATH: ..."; once is enough.
    const std::string what = e.what();
    throw io::InputError(role + " " + (what.starts_with(path + ":") ? what : path + ": " + what));
  }
}

// Runs `body` and maps what it throws to an exit code, printing "gouge NAME: message":
// io::InputError → exit_bad_input,
// StoppedError → exit_stopped, any other exception → exit_failed.
int run_command(const std::string& name, const std::function<int()>& body, std::ostream& err);

}  // namespace gouge::apps
