#pragma once
// A disk of unit thickness (DESIGN.md, "DEM physics contract"): area πR², mass ρπR²,
// moment of inertia mR²/2 about its centre. The one place these are defined; the
// products keep the order ρ·π·R·R so that every caller gets the same bits.
#include <numbers>

namespace gouge::dem {

inline constexpr double pi = std::numbers::pi;

constexpr double disk_area(double radius) { return pi * radius * radius; }
constexpr double disk_mass(double density, double radius) { return density * pi * radius * radius; }
constexpr double disk_inertia(double mass, double radius) { return 0.5 * mass * radius * radius; }

}  // namespace gouge::dem
