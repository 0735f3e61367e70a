#pragma once
// The coupling of a plate disk to its wall (paper, section "Particle-Based Model"):
// f_b = kn δ + γn m v_n, with δ the disk's displacement into its wall from rest and v_n
// its approach velocity; bilateral (the disks are attached, it pulls back too). The one
// definition, for the fixed bottom wall and the moving top wall.
namespace gouge::dem {

struct WallCoupling {
  double force = 0;           // f_b, pushing the disk out of its wall
  double viscous_power = 0;   // γn m v_n² >= 0
  double elastic_energy = 0;  // ½ kn δ²
};

inline WallCoupling wall_coupling(double kn, double gamma_n, double mass, double delta, double approach) {
  return {kn * delta + gamma_n * mass * approach, gamma_n * mass * approach * approach, 0.5 * kn * delta * delta};
}

}  // namespace gouge::dem
