#pragma once
// Shear-band widths of a velocity profile across the layer, by several definitions,
// and the verdict "no localisation" where the profile has no band (docs/coupling.md,
// "Band widths"). Plain data in, plain data out: the same functions measure the DEM's
// coarse-grained profiles and the FE model's after the observation operator.
//
// Every definition is a full width in the units of y, and each is exact for the
// reference band, a Gaussian strain-rate γ̇(y) ∝ exp(−(y − y_c)²/2s²) (velocity an erf):
//   erf fit         w = 2√(2 ln 2) s ≈ 2.355 s, from a weighted least-squares fit of
//                   u = u0 + A erf((y − y_c)/(√2 s)) (variable projection: u0, A linear)
//   fwhm            full width at half maximum of γ̇ = du/dy above its minimum, the FE
//                   model's measure (continuum::half_maximum_width)   (= 2.355 s)
//   interquantile   y_90 − y_10 of ũ = (u − u_bottom)/(u_top − u_bottom)  (= 2.563 s)
//   integral        ΔU / γ̇_max, ΔU the velocity jump across the profile (= 2.507 s)
// so for a Gaussian band they differ by the stated factors and for any other shape by
// what its shape makes them.
#include <string>
#include <vector>

namespace gouge::coupling {

struct VelocityProfile {
  std::vector<double> y;         // bin centres, ascending
  std::vector<double> velocity;  // u_x(y)
  std::vector<double> error;     // its standard error per bin; empty: unknown (estimated from the fit)
};

struct BandWidths {
  bool localised = false;
  std::string verdict;                                            // why localised or not, with the figures
  double layer_height = 0;                                        // y range of the profile
  double erf_fit = 0, fwhm = 0, interquantile = 0, integral = 0;  // NaN where undefined
  double centre = 0;                                              // y_c of the erf fit
  double erf_sigma = 0;                                           // its s
  // Goodness of the two models: χ² of the erf fit (4 parameters) and of a straight line
  // (2 parameters, uniform shear), with the errors given or estimated from the erf fit.
  double chi2_erf = 0, chi2_linear = 0;
  int bins = 0;
};

// A band is reported when the erf fit explains the profile significantly better than
// uniform shear (Δχ² above the 99.9 % point of χ² with 2 degrees of freedom, 13.8) and
// its width is below half the layer; otherwise the verdict says "no localisation" and
// the widths are still given, for what they are. At least 6 bins.
BandWidths measure_band_widths(const VelocityProfile& profile);

}  // namespace gouge::coupling
