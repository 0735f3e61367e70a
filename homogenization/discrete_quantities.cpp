#include "discrete_quantities.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem/contact_kinematics.hpp"
#include "dem/disk.hpp"

namespace gouge::homogenization {

DiskQuantities disk_quantities(const dem::Snapshot& s, double density) {
  DiskQuantities d;
  const std::size_t n = s.radius.size();
  d.mass.resize(n);
  d.inertia.resize(n);
  d.area.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    const double r = s.radius[p];
    d.area[p] = dem::disk_area(r);
    d.mass[p] = dem::disk_mass(density, r);
    d.inertia[p] = dem::disk_inertia(d.mass[p], r);
  }
  return d;
}

CoupleSplit split_couple(double radius_i, double radius_j, double cosserat_i, double cosserat_j) {
  const double s_ij = radius_i * cosserat_i, s_ji = -radius_j * cosserat_j;
  const double rolling = dem::rolling_velocity(s_ij, s_ji);
  CoupleSplit c;
  c.rolling = rolling;
  c.antithetic_i = rolling / radius_i;
  c.antithetic_j = -rolling / radius_j;
  c.homothetic_i = cosserat_i - c.antithetic_i;
  c.homothetic_j = cosserat_j - c.antithetic_j;
  return c;
}

std::vector<ContactQuantities> contact_quantities(const dem::Snapshot& s, double cell_length) {
  const std::size_t nc = s.contact_i.size();
  const std::size_t np = s.x.size();
  const bool kinematics = s.cosserat_i.size() == nc && s.rolling.size() == nc && nc > 0;
  if (!s.contact_moment.empty() && s.contact_moment.size() != nc)
    throw std::runtime_error("the snapshot has " + std::to_string(s.contact_moment.size()) + " contact moments for " +
                             std::to_string(nc) + " contacts");
  std::vector<ContactQuantities> out(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    ContactQuantities& q = out[c];
    q.i = s.contact_i[c];
    q.j = s.contact_j[c];
    if (q.i >= np || q.j >= np)
      throw std::runtime_error("contact " + std::to_string(c) + " names a disk beyond the " + std::to_string(np) +
                               " disks of the snapshot");
    double bx = s.x[q.j] - s.x[q.i];
    if (bx > 0.5 * cell_length) bx -= cell_length;
    if (bx < -0.5 * cell_length) bx += cell_length;
    const double by = s.y[q.j] - s.y[q.i];
    const double d = std::hypot(bx, by);
    q.bx = bx;
    q.by = by;
    const double nx = d > 0 ? bx / d : 1, ny = d > 0 ? by / d : 0;
    const double tx = -ny, ty = nx;
    const double fn = s.normal_force[c], ft = s.tangential_force[c];
    q.fx = fn * nx + ft * tx;
    q.fy = fn * ny + ft * ty;
    const double ri = s.radius[q.i], rj = s.radius[q.j];
    q.tangential_force = ft;
    q.moment = s.contact_moment.empty() ? 0.0 : s.contact_moment[c];
    q.radius_i = ri;
    q.radius_j = rj;
    q.sliding = s.sliding.size() == nc && s.sliding[c] != 0;
    if (kinematics) {
      q.cosserat_i = s.cosserat_i[c];
      q.cosserat_j = s.cosserat_j[c];
      q.dislocation = s.dislocation[c];
      q.sliding_velocity =
          s.sliding_velocity.size() == nc ? s.sliding_velocity[c] : std::numeric_limits<double>::quiet_NaN();
    } else {
      const double vti = s.vx[q.i] * tx + s.vy[q.i] * ty, vtj = s.vx[q.j] * tx + s.vy[q.j] * ty;
      const dem::ContactKinematics k = dem::contact_kinematics(ri, rj, s.spin[q.i], s.spin[q.j], vti, vtj, 0, 1);
      q.cosserat_i = k.cosserat_i;
      q.cosserat_j = k.cosserat_j;
      q.dislocation = k.dislocation;
      q.sliding_velocity = std::numeric_limits<double>::quiet_NaN();
    }
    const CoupleSplit split = split_couple(ri, rj, q.cosserat_i, q.cosserat_j);
    q.homothetic_i = split.homothetic_i;
    q.homothetic_j = split.homothetic_j;
    q.antithetic_i = split.antithetic_i;
    q.antithetic_j = split.antithetic_j;
    q.rolling = split.rolling;
  }
  return out;
}

}  // namespace gouge::homogenization
