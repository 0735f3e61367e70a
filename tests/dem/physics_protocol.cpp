// Short runs of the whole protocol (packing → compression → relaxation → shear) on a
// small scene: the plates' kinematics, non-rotating disks, and the energy audit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dem/critical_state.hpp"
#include "dem/protocol.hpp"
#include "same_state.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;

using test_scenes::small_scene;

void check_kinematics(bool rotation) {
  const SceneParameters scene = small_scene(0.02, rotation);
  Protocol run(scene);
  const double v0 = scene.loading.shear_velocity;
  double free_spin_max = 0;
  std::int64_t shear_steps = 0;
  while (!run.finished()) {
    const bool driven = run.stage() == Stage::shear;  // this step runs with the drive on
    run.advance(1);
    shear_steps += driven ? 1 : 0;
    const Particles& p = run.cell().state().particles;
    const bool shearing = run.stage() == Stage::shear || run.stage() == Stage::finished;
    const double drive = shearing ? v0 : 0.0;
    for (std::size_t k = p.bottom_begin(); k < p.top_begin(); ++k) {
      ASSERT_EQ(p.spin[k], 0.0) << "bottom plate disk " << k;
      ASSERT_EQ(p.vx[k], -drive) << "bottom plate disk " << k;
    }
    for (std::size_t k = p.top_begin(); k < p.size(); ++k) {
      ASSERT_EQ(p.spin[k], 0.0) << "top plate disk " << k;
      ASSERT_EQ(p.vx[k], drive) << "top plate disk " << k;
    }
    for (std::size_t i = 0; i < p.free_count; ++i) {
      if (!rotation) {
        ASSERT_EQ(p.spin[i], 0.0) << "free disk " << i;
      }
      free_spin_max = std::max(free_spin_max, std::abs(p.spin[i]));
    }
  }
  EXPECT_GT(shear_steps, 1000);
  // Plate offset: ∫ 2 v0 dt over the shear steps, exactly.
  EXPECT_NEAR(run.cell().state().totals.plate_offset, 2 * v0 * scene.integration.time_step * shear_steps, 1e-12);
  if (rotation) {
    EXPECT_GT(free_spin_max, 1e-6);  // the free disks did rotate
  }
}

TEST(ProtocolKinematics, PlateDisksNeverRotateAndMoveAtTheDrive) { check_kinematics(true); }

TEST(ProtocolKinematics, NonRotatingFreeDisksNeverRotate) { check_kinematics(false); }

// Continues `prepared` (just entered the shear stage) with the time step divided by
// `refine`, from the very same state, so that runs at different dt differ only by the
// integration error.
CriticalState shear_from(const Protocol& prepared, const SceneParameters& scene, int refine) {
  SceneParameters s = scene;
  s.integration.time_step = scene.integration.time_step / refine;
  ProtocolState ps = prepared.state();
  ps.sample_interval *= refine;
  ps.next_sample_step = prepared.cell().state().totals.steps + ps.sample_interval;
  Protocol run(s, prepared.cell().state(), ps, prepared.series());
  while (!run.finished()) run.advance(100000);
  const CriticalState cs = critical_state(run.series(), s.loading.shear_velocity);
  std::printf("dt %.4f: energy residual %.3e of plate work %.4e (%zu samples)\n", s.integration.time_step,
              cs.energy_residual, cs.plate_work, cs.samples);
  return cs;
}

Protocol prepared_for_shear(const SceneParameters& scene) {
  Protocol run(scene);
  while (run.stage() != Stage::shear) run.advance(1);
  return run;
}

// Plate work = frictional + viscous dissipation + Δ(elastic + kinetic) over the shear
// stage: |residual| < 1 % of the plate work (measured 6.8e-5 at dt = 0.05), and the
// residual shrinks with dt at least at about first order (the contact damping is
// evaluated with the half-step velocity, docs/physics.md): halving dt from the same
// state divides it by more than 1.6 (measured 1.87 and 2.4 on two realisations; a
// broken integrator leaves it near 1 or makes it large).
TEST(EnergyAudit, ClosesAndShrinksWithTheTimeStep) {
  const SceneParameters scene = small_scene(0.1, true);
  const Protocol prepared = prepared_for_shear(scene);
  const CriticalState coarse = shear_from(prepared, scene, 1);
  const CriticalState fine = shear_from(prepared, scene, 2);
  ASSERT_GT(coarse.plate_work, 0);
  ASSERT_GT(coarse.samples, 20u);
  EXPECT_LT(std::abs(coarse.energy_residual), 0.01);
  EXPECT_LT(std::abs(fine.energy_residual), 0.01);
  EXPECT_LT(1.6 * std::abs(fine.energy_residual), std::abs(coarse.energy_residual));
}

// 'Preparation friction' = 0: no contact dissipates by friction before the shear, the
// packing ends denser than the frictional one, and the shear runs at the material's μ.
// A run resumed in the preparation keeps the preparation's μ (bit for bit).
TEST(ProtocolPreparation, FrictionlessPreparationPacksDenserAndShearsWithTheMaterialFriction) {
  const SceneParameters frictional = small_scene(0.02, true);
  SceneParameters frictionless = frictional;
  frictionless.protocol.preparation_friction = 0;
  const Protocol a = prepared_for_shear(frictional);
  const Protocol b = prepared_for_shear(frictionless);
  EXPECT_GT(a.cell().state().totals.frictional_dissipation, 0.0);
  EXPECT_EQ(b.cell().state().totals.frictional_dissipation, 0.0);
  const double gap_a = a.cell().state().walls.gap(), gap_b = b.cell().state().walls.gap();
  std::printf("gap at the shear's start: mu 0.5 prepared %.4f, frictionless %.4f (%.2f %% denser)\n", gap_a, gap_b,
              100 * (1 - gap_b / gap_a));
  // Random close packing of frictionless disks against a frictional one: a few per cent.
  EXPECT_LT(gap_b, 0.99 * gap_a);
  EXPECT_EQ(b.cell().scene().material.contact.friction, frictional.material.contact.friction);

  Protocol whole(frictionless);
  whole.advance(2000);
  ASSERT_EQ(whole.stage(), Stage::compression);
  Protocol resumed(frictionless, whole.cell().state(), whole.state(), whole.series());
  EXPECT_EQ(resumed.cell().scene().material.contact.friction, 0.0);
  whole.advance(3000);
  resumed.advance(3000);
  EXPECT_EQ(whole.cell().state().totals.frictional_dissipation, 0.0);
  test_scenes::expect_same_state(whole.cell().state(), resumed.cell().state(), "resumed in the compression");
}

TEST(ProtocolPreparation, RefusesANegativeFrictionOtherThanTheMaterialsMarker) {
  SceneParameters s = small_scene(0.02, true);
  s.protocol.preparation_friction = -0.5;
  try {
    s.validate();
    FAIL() << "a preparation friction of -0.5 was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("Preparation friction"), std::string::npos) << e.what();
  }
}

}  // namespace
