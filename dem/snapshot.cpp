#include "snapshot.hpp"

#include "contact_laws.hpp"

namespace gouge::dem {

std::vector<double> unwrapped_x(const Particles& p, double length) {
  std::vector<double> x(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) x[i] = p.x[i] + p.image[i] * length;
  return x;
}

void append_kinematics(Snapshot& s, const ContactKinematics& k) {
  s.objective_i.push_back(k.objective_i);
  s.objective_j.push_back(k.objective_j);
  s.rigid_body.push_back(k.rigid_body);
  s.branch_rotation.push_back(k.branch_rotation);
  s.cosserat_i.push_back(k.cosserat_i);
  s.cosserat_j.push_back(k.cosserat_j);
  s.rolling.push_back(k.rolling);
  s.dislocation.push_back(k.dislocation);
  s.sliding_velocity.push_back(k.sliding);
  s.antithetic.push_back(k.antithetic ? 1 : 0);
}

Snapshot take_snapshot(const ShearCell& cell, bool kinematics, int stage, double shear_strain,
                       const std::vector<double>& reference_x, const std::vector<double>& reference_y) {
  const Particles& p = cell.state().particles;
  Snapshot s;
  s.step = cell.state().totals.steps;
  s.time = cell.state().totals.time;
  s.shear_strain = shear_strain;
  s.stage = stage;
  s.x = p.x;
  s.y = p.y;
  s.radius = p.radius;
  s.vx = p.vx;
  s.vy = p.vy;
  s.spin = p.spin;
  const std::vector<double> ux = unwrapped_x(p, cell.cell().length);
  s.displacement_x.resize(p.size(), 0.0);
  s.displacement_y.resize(p.size(), 0.0);
  if (reference_x.size() == p.size()) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      s.displacement_x[i] = ux[i] - reference_x[i];
      s.displacement_y[i] = p.y[i] - reference_y[i];
    }
  }
  s.kind.reserve(p.size());
  for (DiskKind k : p.kind) s.kind.push_back(static_cast<std::uint8_t>(k));
  const bool moments =
      with_contact_law(cell.scene().material, []<class Law>(std::type_identity<Law>) { return Law::has_moment; });
  for (const ContactRecord& c : cell.contacts()) {
    if (moments) s.contact_moment.push_back(c.moment);
    s.contact_i.push_back(c.i);
    s.contact_j.push_back(c.j);
    s.normal_force.push_back(c.normal_force);
    s.tangential_force.push_back(c.tangential_force);
    s.tangential_displacement.push_back(c.tangential_displacement);
    s.sliding.push_back(c.sliding ? 1 : 0);
    if (kinematics) append_kinematics(s, c.kinematics);
  }
  if (kinematics) s.cosserat_rotation = cell.mean_cosserat_rotation();
  return s;
}

}  // namespace gouge::dem
