#pragma once
// Bad input to any stage (a scene's parameter, a coarse-graining option, an FE
// parameter): the one error type of the project for what a user typed. It names the
// input, the value given and what is allowed, so that a front end can print it as it
// is, or map the name to its own spelling (the command line maps option fields to
// flags, apps/command_line.hpp). Libraries name their own inputs, never CLI flags.
// Header-only, so that the engine (which links nothing) can throw it.
#include <stdexcept>
#include <string>

namespace gouge::io {

class InputError : public std::runtime_error {
 public:
  // kind "parameter" (a parameter file's entry), "option" (a field of a library's
  // options struct, e.g. CoarseGrainOptions::width) or "flag" (a command-line flag).
  // The message reads "parameter 'Time step' = 2: must be in (0, 1.25)", or for a flag
  // "--width 0.5: smaller than ...".
  InputError(std::string kind, std::string name, std::string value, std::string allowed)
      : std::runtime_error(describe(kind, name, value, allowed)),
        kind_(std::move(kind)),
        name_(std::move(name)),
        value_(std::move(value)),
        allowed_(std::move(allowed)) {}
  // A message composed by the caller that names no single input (a file that cannot be
  // read, a syntax error with its line number).
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  const std::string& kind() const { return kind_; }    // empty for a composed message
  const std::string& name() const { return name_; }    // 'Section/Entry', or an option field
  const std::string& value() const { return value_; }  // as given
  const std::string& allowed() const { return allowed_; }

  static std::string describe(const std::string& kind, const std::string& name, const std::string& value,
                              const std::string& allowed) {
    if (kind == "flag") return name + " " + value + ": " + allowed;
    return kind + " '" + name + "' = " + value + ": " + allowed;
  }

 private:
  std::string kind_, name_, value_, allowed_;
};

}  // namespace gouge::io
