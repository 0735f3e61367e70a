// Scene validation (dem/scene.cpp): every ParameterError names the parameter and its
// value. The expected text "'Name' = value" is built the way an ostream prints it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>

#include "dem/scene.hpp"

namespace {

using namespace gouge::dem;

std::string named(const std::string& name, double value) {
  std::ostringstream s;
  s << "'" << name << "' = " << value;
  return s.str();
}

void expect_error(const std::function<void(SceneParameters&)>& change, const std::string& name, double value,
                  const std::string& also = "") {
  SceneParameters s;
  change(s);
  try {
    s.validate();
    ADD_FAILURE() << name << " = " << value << " was accepted";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(named(name, value)), std::string::npos) << what;
    if (!also.empty()) {
      EXPECT_NE(what.find(also), std::string::npos) << what;
    }
  }
}

TEST(SceneValidation, DefaultsAreValid) { EXPECT_NO_THROW(SceneParameters{}.validate()); }

TEST(SceneValidation, EachErrorNamesItsParameterAndValue) {
  expect_error([](auto& s) { s.cell.disk_count = 0; }, "Number of disks", 0);
  expect_error([](auto& s) { s.cell.min_radius_factor = 0; }, "Minimum radius factor", 0);
  expect_error([](auto& s) { s.cell.max_radius_factor = 0.4; }, "Maximum radius factor", 0.4,
               "'Minimum radius factor'");
  expect_error([](auto& s) { s.material.contact.mean_radius = 0; }, "Mean radius", 0);
  expect_error([](auto& s) { s.cell.length = 9.2; }, "Cell length", 9.2);
  expect_error([](auto& s) { s.cell.initial_solid_fraction = 0; }, "Initial solid fraction", 0);
  expect_error([](auto& s) { s.cell.initial_solid_fraction = 0.7; }, "Initial solid fraction", 0.7);
  expect_error([](auto& s) { s.material.contact.normal_stiffness = 0; }, "Normal stiffness", 0);
  expect_error([](auto& s) { s.material.contact.tangential_stiffness = -1; }, "Tangential stiffness", -1);
  expect_error([](auto& s) { s.material.density = 0; }, "Density", 0);
  expect_error([](auto& s) { s.integration.time_step = 0; }, "Time step", 0);
  expect_error([](auto& s) { s.integration.verlet_skin = 0; }, "Verlet skin", 0);
  expect_error([](auto& s) { s.integration.minimum_skin = 0; }, "Minimum Verlet skin", 0);
  expect_error([](auto& s) { s.integration.maximum_skin = 0.001; }, "Maximum Verlet skin", 0.001,
               "'Minimum Verlet skin'");
  expect_error([](auto& s) { s.integration.verlet_skin = 0.6; }, "Verlet skin", 0.6, "'Adaptive skin'");
  expect_error([](auto& s) { s.loading.pressure = 0; }, "Pressure", 0);
  expect_error([](auto& s) { s.loading.shear_velocity = 0; }, "Shear velocity", 0);
  expect_error([](auto& s) { s.protocol.shear_strain = 0; }, "Shear strain", 0);
}

// The elastic probe's entries (docs/physics.md, "Elastic probe"): each bound, and the
// edges that are allowed.
TEST(SceneValidation, ElasticProbeEntriesOutOfRange) {
  expect_error([](auto& s) { s.protocol.probe_shear_strain = 0; }, "Probe shear strain", 0, "(0, 0.01]");
  expect_error([](auto& s) { s.protocol.probe_shear_strain = -1e-4; }, "Probe shear strain", -1e-4);
  expect_error([](auto& s) { s.protocol.probe_shear_strain = 0.011; }, "Probe shear strain", 0.011, "(0, 0.01]");
  expect_error([](auto& s) { s.protocol.probe_pressure_step = 0; }, "Probe pressure step", 0, "(0, 0.5]");
  expect_error([](auto& s) { s.protocol.probe_pressure_step = 0.6; }, "Probe pressure step", 0.6, "(0, 0.5]");
  expect_error([](auto& s) { s.protocol.probe_time = -1; }, "Probe time", -1, "0 (automatic)");
  // At least 128 time steps (one per sample of a phase): 6.4 at dt = 0.05.
  expect_error([](auto& s) { s.protocol.probe_time = 6; }, "Probe time", 6, "6.4");
  expect_error([](auto& s) { s.protocol.probe_shear_strain = std::nan(""); }, "Probe shear strain", std::nan(""));
  SceneParameters s;
  s.protocol.elastic_probe = true;
  s.protocol.probe_shear_strain = 0.01;
  s.protocol.probe_pressure_step = 0.5;
  s.protocol.probe_time = 6.4;
  EXPECT_NO_THROW(s.validate());
}

// The automatic probe time: 400 contact durations π sqrt(m0 / (2 kn)), m0 = ρ π R0².
TEST(SceneValidation, AutomaticProbeTimeFollowsTheContactDuration) {
  SceneParameters s;
  const double t_n = std::numbers::pi * std::sqrt(std::numbers::pi / 2);
  EXPECT_NEAR(probe_phase_time(s), 400 * t_n, 1e-9);
  EXPECT_NEAR(probe_phase_time(s), 1575.0, 0.1);
  s.material.contact.normal_stiffness = 4;
  EXPECT_NEAR(probe_phase_time(s), 200 * t_n, 1e-9);
  s.protocol.probe_time = 100;
  EXPECT_EQ(probe_phase_time(s), 100);
}

TEST(SceneValidation, AFixedSkinNeedNotLieInTheAdaptiveRange) {
  SceneParameters s;
  s.integration.adaptive_skin = false;
  s.integration.verlet_skin = 0.6;
  EXPECT_NO_THROW(s.validate());
}

TEST(SceneValidation, CellLengthMustHoldThreeReaches) {
  // 3 × (2 × 1.5 R0 + skin 0.1) = 9.3.
  expect_error([](auto& s) { s.cell.length = 9.2; }, "Cell length", 9.2, "9.3");
  SceneParameters s;
  s.cell.length = 10;
  EXPECT_NO_THROW(s.validate());
}

TEST(SceneValidation, TimeStepBeyondTheVerletLimit) {
  // Verlet limit 2/ω for a pair of the smallest disks: m_min = ρ π (0.5 R0)²,
  // ω² = kn / (m_min / 2), so dt_max = 2 sqrt(m_min / (2 kn)) = 1.2533 for the defaults.
  const double m_min = std::numbers::pi * 0.25;
  const double limit = 2 * std::sqrt(m_min / 2);
  std::ostringstream text;
  text << limit;
  expect_error([&](auto& s) { s.integration.time_step = limit * 1.01; }, "Time step", limit * 1.01, text.str());
  SceneParameters s;
  s.integration.time_step = limit * 0.99;
  EXPECT_NO_THROW(s.validate());
  // Stiffer contacts lower the limit as 1/sqrt(kn).
  s.material.contact.normal_stiffness = 4;
  EXPECT_THROW(s.validate(), ParameterError);
  s.integration.time_step = 0.49 * limit;
  EXPECT_NO_THROW(s.validate());
}

TEST(SceneValidation, RollingStiffnessBeyondTheSpinOscillatorLimit) {
  // docs/physics.md, "Rolling resistance": β < 4 (√(1+ζ²) − ζ)² m_min / (2 z kt dt²),
  // z = 6, ζ = √3 η_r; 386 for the defaults (kt = 0.1, dt = 0.05, η_r = 0.3), where the
  // quick scene measured β = 300 stable and β = 1000 not.
  const double m_min = std::numbers::pi * 0.25, zeta = std::sqrt(3.0) * 0.3;
  const double factor = std::sqrt(1 + zeta * zeta) - zeta;
  const double limit = 4 * factor * factor * m_min / (2 * 6 * 0.1 * 0.05 * 0.05);
  EXPECT_NEAR(limit, 386.3, 0.1);
  std::ostringstream text;
  text << limit;
  const auto rolling = [](SceneParameters& s, double beta) {
    s.material.rolling.friction = 10;
    s.material.rolling.stiffness_factor = beta;
  };
  expect_error([&](auto& s) { rolling(s, 1000); }, "Rolling stiffness", 1000, text.str());
  expect_error([&](auto& s) { rolling(s, limit * 1.01); }, "Rolling stiffness", limit * 1.01, text.str());
  SceneParameters s;
  rolling(s, 300);
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
