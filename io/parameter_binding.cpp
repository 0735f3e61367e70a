#include "parameter_binding.hpp"

#include <deal.II/base/parameter_handler.h>

#include <charconv>
#include <type_traits>

#include "io/input_error.hpp"

namespace gouge::io {

std::string ParameterBinder::text(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

void ParameterBinder::enter(const std::string& section) {
  prm_.enter_subsection(section);
  section_ += (section_.empty() ? "" : "/") + section;
}
void ParameterBinder::leave() {
  prm_.leave_subsection();
  const std::size_t slash = section_.rfind('/');
  section_.resize(slash == std::string::npos ? 0 : slash);
}

template <class Get>
auto ParameterBinder::get(const std::string& name, const dealii::Patterns::PatternBase& pattern, Get get) const {
  try {
    return get();
  } catch (const std::exception&) {
    std::string allowed = pattern.description(dealii::Patterns::PatternBase::Text);
    for (std::size_t at = allowed.find("MAX_DOUBLE"); at != std::string::npos; at = allowed.find("MAX_DOUBLE", at))
      allowed.replace(at, 10, "1.8e308");
    throw InputError("parameter", section_.empty() ? name : section_ + "/" + name, prm_.get(name),
                     std::string(std::is_floating_point_v<decltype(get())>
                                     ? "a double cannot hold it (beyond 1.8e308, or below 2.2e-308 and not 0)"
                                     : "not an integer of its range") +
                         "; allowed: " + allowed);
  }
}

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
    value = get(name, pattern, [&] { return prm_.get_double(name); });
}

void ParameterBinder::operator()(const std::string& name, int& value, const dealii::Patterns::PatternBase& pattern,
                                 const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, std::to_string(value), pattern, doc);
  else
    value = static_cast<int>(get(name, pattern, [&] { return prm_.get_integer(name); }));
}

void ParameterBinder::operator()(const std::string& name, std::uint64_t& value,
                                 const dealii::Patterns::PatternBase& pattern, const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, std::to_string(value), pattern, doc);
  else
    value = static_cast<std::uint64_t>(get(name, pattern, [&] { return prm_.get_integer(name); }));
}

void ParameterBinder::operator()(const std::string& name, bool& value, const dealii::Patterns::PatternBase& pattern,
                                 const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, value ? "true" : "false", pattern, doc);
  else
    value = prm_.get_bool(name);
}

void ParameterBinder::operator()(const std::string& name, std::string& value,
                                 const dealii::Patterns::PatternBase& pattern, const std::string& doc) {
  if (mode_ == Mode::declare)
    declare(name, value, pattern, doc);
  else
    value = prm_.get(name);
}

}  // namespace gouge::io
