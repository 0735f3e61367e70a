#pragma once
// The explicit terms of velocity Verlet besides the contact spring, and the time steps
// they allow (docs/stability.md). validate() bounds dt by the contact spring of the two
// smallest disks only; a dashpot or a body viscosity is integrated explicitly too, and
// with a large coefficient it, not the spring, sets the limit. So does the top wall's
// vertical equation when 'Plate mass' is light. The stability matrix found each of these
// as an instability whose diagnosis blamed the contacts' softness: these limits name
// the real cause (appended by Protocol::advance to an InstabilityError) and are the
// bounds a validation can use.
//
// Each limit is on rate × dt for a velocity-proportional force -c v on a mass m,
// rate = c / m: the half-step kick then multiplies v by (1 - rate dt), and velocity
// Verlet with it diverges beyond rate dt = 2 (measured on the 400-disk quick cell at
// dt = 0.05: a preparation viscosity of 20 runs, 30 blows up, where the spin's rate
// 2 gamma gives 2 and 3; the plate coupling's normal damping 20 runs, 39 blows up).
#include <string>
#include <vector>

#include "scene.hpp"

namespace gouge::dem {

struct ExplicitLimit {
  std::string parameter;  // the scene entry, as the parameter file spells it
  double value = 0;       // its value
  double rate_dt = 0;     // its rate × 'Time step'
  double limit = 2;       // the largest stable rate × dt
  std::string term;       // the force it sets, in words
};

// The explicit terms of `scene` whose rate × dt reaches their limit: the body viscosity
// in force (`viscosity`, named `viscosity_parameter`: 'Body viscosity' in the shear
// stage, 'Preparation viscosity' before), the plate coupling's and the contacts'
// dashpots, and the top wall on the springs of its `top_plate_disks` disks. Empty for
// the defaults.
std::vector<ExplicitLimit> explicit_limits_exceeded(const SceneParameters& scene, double viscosity,
                                                    const std::string& viscosity_parameter,
                                                    std::size_t top_plate_disks);

// What would be stable instead: "lower 'P' below v, or 'Time step' below t" (for the
// wall's mass: raise it).
std::string stable_alternative(const ExplicitLimit& e, double time_step);

// The same, as one sentence for a diagnosis, with the value of each parameter and of
// 'Time step' (= time_step now) that would be stable ("" when none is exceeded).
std::string explicit_limits_diagnosis(const std::vector<ExplicitLimit>& exceeded, double time_step);

}  // namespace gouge::dem
