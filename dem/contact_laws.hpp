#pragma once
// The registered contact laws: the one place that maps a scene's material to the law
// the engine runs (docs/contact-laws.md). The engine instantiates its pair pass for each
// law listed here; a law is a type with the interface of contact_pair.hpp.
#include <cstddef>
#include <string>
#include <type_traits>

#include "contact_law.hpp"
#include "rolling_resistance_law.hpp"
#include "scene.hpp"

namespace gouge::dem {

// The law of type Law for a scene's material.
template <class Law>
Law make_contact_law(const MaterialParameters& m) {
  if constexpr (std::is_same_v<Law, RollingResistanceLaw>)
    return Law(m.contact, m.rolling);
  else
    return Law(m.contact);
}

// Calls f(std::type_identity<Law>{}) with the scene's law type; the caller constructs the
// law where it uses it (make_contact_law). With 'Rolling friction' = 0 the scene runs the
// paper's law alone (a history of one double per pair), whatever the other rolling
// parameters.
template <class F>
decltype(auto) with_contact_law(const MaterialParameters& m, F&& f) {
  if (m.rolling.friction > 0) return f(std::type_identity<RollingResistanceLaw>{});
  return f(std::type_identity<ContactLaw>{});
}

// Doubles of history per pair, and the law's name, for the scene's material.
inline std::size_t contact_history_size(const MaterialParameters& m) {
  return with_contact_law(m, []<class Law>(std::type_identity<Law>) { return Law::history_size; });
}
inline bool contact_law_has_history(const MaterialParameters& m) {
  return with_contact_law(m,
                          [&]<class Law>(std::type_identity<Law>) { return make_contact_law<Law>(m).has_history(); });
}
inline std::string contact_law_name(const MaterialParameters& m) {
  return with_contact_law(m, []<class Law>(std::type_identity<Law>) { return std::string(Law::name); });
}

}  // namespace gouge::dem
