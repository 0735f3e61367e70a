#include "round_trip.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "homogenization/kernel.hpp"

namespace gouge::coupling::round_trip {

CalibrationData cell() {
  CalibrationData d;
  d.cell_length = 30;
  d.pressure = 1e-3;
  d.shear_velocity = 1e-4;
  d.mean_radius = 1;
  d.initial_gap = 30;
  d.strain_max = 0.6;
  ProfileObservation o;
  o.strain_from = 0.3;
  o.strain_to = 0.6;
  o.gap = d.initial_gap;
  o.mid_plane = 0.5 * d.initial_gap;
  o.kernel_width = 1;
  o.kernel_cutoff = 3;
  for (double y = 0.5; y < d.initial_gap; y += 2) o.y.push_back(y);
  d.profiles.push_back(o);
  return d;
}

CalibrationSettings fit_settings(const double poisson_ratio) {
  CalibrationSettings s;
  s.profile_points = 0;
  s.hold = {{Parameter::poisson_ratio, poisson_ratio}};
  // The truths' plates do not rotate; which condition the data prefer is not what the
  // round trips test, and choosing it doubles the fit.
  s.plate_rotation = "fixed";
  return s;
}

ForwardSettings truth_settings(const unsigned int refinement, const unsigned int step_refinement) {
  const CalibrationSettings defaults;
  ForwardSettings f = forward_settings(cell(), defaults);
  f.cells *= refinement;
  f.steps *= step_refinement;
  return f;
}

namespace {
// AR(1) noise of integrated correlation time τ samples: a = (τ − 1)/(τ + 1).
double ar1_coefficient(const double tau) { return (tau - 1) / (tau + 1); }

// The truth's series sampled 1000 times per unit strain, linear between its steps (and from
// 0 before the first), with AR(1) noise, binned as a run's series are.
BinnedCurve noisy_series(const ForwardResult& r, const std::vector<double>& model, const CalibrationData& d,
                         const double sigma, std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  const double a = ar1_coefficient(15);
  std::vector<double> strain, value;
  double noise = sigma * normal(random);
  for (int k = 1; k <= 600; ++k) {
    const double g = k / 1000.0;
    const auto it = std::lower_bound(r.strain.begin(), r.strain.end(), g);
    const std::size_t j = std::min<std::size_t>(it - r.strain.begin(), r.strain.size() - 1);
    const double lo = j == 0 ? 0.0 : r.strain[j - 1], vlo = j == 0 ? 0.0 : model[j - 1];
    const double t = (g - lo) / (r.strain[j] - lo);
    noise = a * noise + std::sqrt(1 - a * a) * sigma * normal(random);
    strain.push_back(g);
    value.push_back((1 - t) * vlo + t * model[j] + noise);
  }
  return bin_curve(strain, value, 0.02, d.strain_max, 0.3);
}

// One snapshot's noise at the bins: white noise on a grid of spacing w/10 across the layer,
// smoothed by the DEM's kernel (as a coarse-grained field smooths its grains' scatter) and
// scaled to unit variance at each bin.
class SmoothedNoise {
 public:
  SmoothedNoise(const ProfileObservation& o) {
    const homogenization::Kernel kernel(homogenization::parse_kernel_type(o.kernel), o.kernel_width, o.kernel_cutoff);
    const double dy = 0.1 * o.kernel_width, bottom = o.mid_plane - 0.5 * o.gap;
    grid_ = static_cast<std::size_t>(std::ceil(o.gap / dy));
    for (const double y : o.y) {
      std::vector<double> w(grid_);
      double norm = 0;
      for (std::size_t g = 0; g < grid_; ++g) {
        w[g] = kernel.value_1d(y - (bottom + (g + 0.5) * dy));
        norm += w[g] * w[g];
      }
      for (double& x : w) x /= std::sqrt(norm);
      weights_.push_back(std::move(w));
    }
  }
  std::vector<double> draw(std::mt19937_64& random) const {
    std::normal_distribution<double> normal;
    std::vector<double> white(grid_);
    for (double& x : white) x = normal(random);
    std::vector<double> out;
    for (const std::vector<double>& w : weights_) {
      double s = 0;
      for (std::size_t g = 0; g < grid_; ++g) s += w[g] * white[g];
      out.push_back(s);
    }
    return out;
  }

 private:
  std::size_t grid_ = 0;
  std::vector<std::vector<double>> weights_;  // per bin
};

// The mean over snapshots of a field with AR(1)-in-time, kernel-smoothed noise whose
// mean has the error `sigma`, and the batch-means estimate of that error.
void correlated_profile(const std::vector<double>& model, const double sigma, const SmoothedNoise& smoothing,
                        std::mt19937_64& random, std::vector<double>& value, std::vector<double>& error) {
  constexpr int snapshots = 240, batches = 12, per_batch = snapshots / batches;
  constexpr double tau = 5;
  const double a = ar1_coefficient(tau), per_snapshot = sigma * std::sqrt(snapshots / tau);
  const std::size_t n = model.size();
  std::vector<double> noise = smoothing.draw(random);
  std::vector<std::vector<double>> batch_mean(batches, std::vector<double>(n, 0.0));
  for (int t = 0; t < snapshots; ++t) {
    if (t > 0) {
      const std::vector<double> fresh = smoothing.draw(random);
      for (std::size_t b = 0; b < n; ++b) noise[b] = a * noise[b] + std::sqrt(1 - a * a) * fresh[b];
    }
    for (std::size_t b = 0; b < n; ++b) batch_mean[t / per_batch][b] += per_snapshot * noise[b] / per_batch;
  }
  value.assign(n, 0.0);
  error.assign(n, 0.0);
  for (std::size_t b = 0; b < n; ++b) {
    double mean = 0, square = 0;
    for (const auto& m : batch_mean) mean += m[b] / batches;
    for (const auto& m : batch_mean) square += (m[b] - mean) * (m[b] - mean);
    value[b] = model[b] + mean;
    error[b] = std::sqrt(square / (batches - 1) / batches);
  }
}
}  // namespace

CalibrationData observed(const ForwardResult& r, const Noise noise, std::mt19937_64& random) {
  CalibrationData d = cell();
  d.mu = noisy_series(r, r.mu, d, 0.02, random);
  d.dilation = noisy_series(r, r.dilation, d, 0.02, random);
  d.dilation_fit_to = d.strain_max;
  d.critical_state_from = 0.3;
  d.mu_s = d.mu.value.back();
  d.mu_s_err = d.mu.error.back();
  ProfileObservation& p = d.profiles.front();
  const WindowProfiles& w = r.windows.front();
  const std::vector<double> v = observe(w, w.velocity, p), sp = observe(w, w.spin, p),
                            c = observe(w, w.cosserat_rotation, p);
  if (noise == Noise::independent_profiles) {
    std::normal_distribution<double> normal;
    for (std::size_t b = 0; b < p.y.size(); ++b) {
      p.velocity.push_back(v[b] + 0.03 * normal(random));
      p.velocity_err.push_back(0.03);
      p.spin.push_back(sp[b] + 0.05 * normal(random));
      p.spin_err.push_back(0.05);
      p.cosserat.push_back(c[b] + 0.05 * normal(random));
      p.cosserat_err.push_back(0.05);
    }
  } else {
    const SmoothedNoise smoothing(p);
    correlated_profile(v, 0.03, smoothing, random, p.velocity, p.velocity_err);
    correlated_profile(sp, 0.05, smoothing, random, p.spin, p.spin_err);
    correlated_profile(c, 0.05, smoothing, random, p.cosserat, p.cosserat_err);
  }
  p.skew_stress.assign(p.y.size(), NAN);
  p.skew_stress_err.assign(p.y.size(), NAN);
  return d;
}

int draws_from_environment(const int fallback) {
  const char* n = std::getenv("GOUGE_ROUND_TRIP_DRAWS");
  return n ? std::max(1, std::atoi(n)) : fallback;
}

bool Coverage::within_binomial_band() const {
  const double expected = 0.68 * cases, sd = std::sqrt(cases * 0.68 * 0.32);
  return cases > 0 && std::abs(covered - expected) <= 3 * sd;
}

Coverage run(const std::string& name, const ForwardResult& truth, const MaterialParameters& truth_parameters,
             const std::vector<Parameter>& compared, const Noise noise, const int draws, const unsigned int seed,
             const CalibrationSettings& settings) {
  if (!truth.converged) throw std::runtime_error(name + ": the truth does not converge: " + truth.failure);
  std::vector<CalibrationData> data;
  for (int k = 0; k < draws; ++k) {
    std::mt19937_64 random(seed + static_cast<unsigned int>(k));
    data.push_back(observed(truth, noise, random));
  }
  // The draws are independent: they run on every core, in order of submission.
  std::vector<CalibrationResult> results(data.size());
  std::vector<double> seconds(data.size());
  const unsigned int cores = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::future<void>> tasks;
  for (std::size_t k = 0; k < data.size(); ++k) {
    tasks.push_back(std::async(std::launch::async, [&, k] {
      const auto start = std::chrono::steady_clock::now();
      results[k] = calibrate(data[k], settings);
      seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }));
    if (tasks.size() == cores || k + 1 == data.size()) {
      for (auto& t : tasks) t.get();
      tasks.clear();
    }
  }
  Coverage c;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const CalibrationResult& r = results[k];
    ++c.draws;
    if (!r.converged) {
      ++c.failed;
      std::cout << "  " << name << ", draw " << k << ": not converged: " << r.message << "\n";
      continue;
    }
    c.birge_sum += r.birge_ratio;
    const bool flagged = !r.model_misfit.empty();
    c.flagged += flagged ? 1 : 0;
    c.seconds.push_back(seconds[k]);
    c.solves.push_back(r.forward_solves);
    for (const Parameter p : compared) {
      const ParameterResult& pr = r.parameters[static_cast<std::size_t>(p)];
      if (!pr.identified) continue;
      const double t = value_of(truth_parameters, p);
      const bool in_one = std::abs(pr.value - t) <= pr.error, in_three = std::abs(pr.value - t) <= 3 * pr.error;
      ++c.all_cases;
      c.all_covered += in_one ? 1 : 0;
      if (!flagged) {
        ++c.cases;
        c.covered += in_one ? 1 : 0;
        c.within_three += in_three ? 1 : 0;
      }
      if (k == 0) {
        std::ostringstream line;
        line << info(p).name << " " << pr.value << " ± " << pr.error << " (truth " << t << ")"
             << (flagged ? " [model misfit flagged]" : "");
        c.first_draw.push_back(line.str());
      }
    }
  }
  std::cout << "round trip [" << name << "]: draw 0:";
  for (const std::string& l : c.first_draw) std::cout << " " << l << ";";
  std::cout << "\nround trip [" << name << "]: " << c.draws << " draws (" << c.failed << " failed, " << c.flagged
            << " flagged as a model misfit); of the draws not flagged, the 68 % intervals cover the truth in "
            << c.covered << " of " << c.cases << " cases (" << c.fraction()
            << "; band 68 % ± 3 binomial sd: " << 0.68 * c.cases - 3 * std::sqrt(c.cases * 0.68 * 0.32) << " to "
            << 0.68 * c.cases + 3 * std::sqrt(c.cases * 0.68 * 0.32) << "), within 3 sigma: " << c.within_three << " ("
            << c.within_three_fraction() << "); of all draws, " << c.all_covered << " of " << c.all_cases
            << "; mean Birge ratio " << c.mean_birge() << "\nround trip [" << name
            << "]: seconds and forward solves per draw:";
  for (std::size_t k = 0; k < c.seconds.size(); ++k) std::cout << " " << c.seconds[k] << " s/" << c.solves[k];
  std::cout << std::endl;
  return c;
}

}  // namespace gouge::coupling::round_trip
