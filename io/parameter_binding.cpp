#include "parameter_binding.hpp"

#include <deal.II/base/parameter_handler.h>

#include <charconv>

namespace gouge::io {

std::string ParameterBinder::text(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

void ParameterBinder::enter(const std::string& section) { prm_.enter_subsection(section); }
void ParameterBinder::leave() { prm_.leave_subsection(); }

void ParameterBinder::declare(const std::string& name, const std::string& default_text,
                              const dealii::Patterns::PatternBase& pattern, const std::string& doc) {
  prm_.declare_entry(
      name, default_text, pattern,
      allowed_in_doc_ ? doc + " Allowed: " + pattern.description(dealii::Patterns::PatternBase::Text) + "." : doc);
}

void ParameterBinder::operator()(const std::string& name, double& value, const dealii::Patterns::PatternBase& pattern,
                                 const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, text(value), pattern, doc);
  else
    value = prm_.get_double(name);
}

void ParameterBinder::operator()(const std::string& name, int& value, const dealii::Patterns::PatternBase& pattern,
                                 const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, std::to_string(value), pattern, doc);
  else
    value = static_cast<int>(prm_.get_integer(name));
}

void ParameterBinder::operator()(const std::string& name, std::uint64_t& value,
                                 const dealii::Patterns::PatternBase& pattern, const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, std::to_string(value), pattern, doc);
  else
    value = static_cast<std::uint64_t>(prm_.get_integer(name));
}

void ParameterBinder::operator()(const std::string& name, bool& value, const dealii::Patterns::PatternBase& pattern,
                                 const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, value ? "true" : "false", pattern, doc);
  else
    value = prm_.get_bool(name);
}

}  // namespace gouge::io
