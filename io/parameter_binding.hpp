#pragma once
// Each entry of a parameter file named once. A front end writes one function that
// binds every entry to the member it sets; run with a binder in `declare` mode it
// declares the entries (the members' values are the defaults), in `read` mode it sets
// the members from a parsed ParameterHandler. This is deal.II's add_parameter idea
// (step-86) without its conversion of defaults to text: the defaults are printed as
// the shortest text that reads back as the same double, so that a parameter file
// written by one version reads the same in the next and resumed runs can compare
// their parameter texts.
#include <cstdint>
#include <string>

namespace dealii {
class ParameterHandler;
namespace Patterns {
class PatternBase;
}
}  // namespace dealii

namespace gouge::io {

class ParameterBinder {
 public:
  enum class Mode { declare, read };
  // `allowed_in_doc`: each entry's documentation ends with "Allowed: <its pattern>.",
  // so that the printed file is the parameter reference.
  ParameterBinder(dealii::ParameterHandler& prm, Mode mode, bool allowed_in_doc = true)
      : prm_(prm), mode_(mode), allowed_in_doc_(allowed_in_doc) {}

  void enter(const std::string& section);
  void leave();

  void operator()(const std::string& name, double& value, const dealii::Patterns::PatternBase& pattern,
                  const std::string& doc);
  void operator()(const std::string& name, int& value, const dealii::Patterns::PatternBase& pattern,
                  const std::string& doc);
  void operator()(const std::string& name, std::uint64_t& value, const dealii::Patterns::PatternBase& pattern,
                  const std::string& doc);
  void operator()(const std::string& name, bool& value, const dealii::Patterns::PatternBase& pattern,
                  const std::string& doc);
  void operator()(const std::string& name, std::string& value, const dealii::Patterns::PatternBase& pattern,
                  const std::string& doc);

  // The shortest text that reads back as the same double ("1e-04", "0.1", "2000").
  static std::string text(double value);

 private:
  void declare(const std::string& name, const std::string& default_text, const dealii::Patterns::PatternBase& pattern,
               const std::string& doc);
  // prm's value of `name` through `get`; a value the pattern passed but that does not
  // convert (1e-320, a subnormal double) throws io::InputError naming the entry, its
  // value and the allowed range.
  template <class Get>
  auto get(const std::string& name, const dealii::Patterns::PatternBase& pattern, Get get) const;
  dealii::ParameterHandler& prm_;
  Mode mode_;
  bool allowed_in_doc_;
  std::string section_;  // "Section/Subsection" entered, for the errors
};

}  // namespace gouge::io
