// `gouge cg --fields`: a field computed alone, or with any other selection, is bit for
// bit the field of the full computation (grid, profile, per snapshot, profile noise);
// the declared sums of each field (fields.hpp, sums_read_by) are all its formula reads;
// the file holds only the selection and says so; a reader missing a field is told
// which one and how to get it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cg_helpers.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/discrete_quantities.hpp"
#include "homogenization/field_sums.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::testing {
namespace {

using namespace homogenization;

constexpr double length = 20;

// Sheared-looking snapshots: random velocities and spins, contacts with forces and the
// DEM's contact kinematics (so that every field, the sliding intensity too, is defined).
std::vector<dem::Snapshot> moving_snapshots(int count) {
  const dem::Snapshot base = random_packing(length, 10, 70, 5);
  std::vector<dem::Snapshot> out;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (int k = 0; k < count; ++k) {
    dem::Snapshot s = base;
    s.step = k;
    s.time = k;
    s.shear_strain = 0.1 * k;
    for (std::size_t p = 0; p < s.x.size(); ++p) {
      s.vx[p] = 0.1 * s.y[p] + 0.02 * g(rng);
      s.vy[p] = 0.02 * g(rng);
      s.spin[p] = -0.05 + 0.02 * g(rng);
    }
    add_neighbour_contacts(s, length, 1.3, 1e-3, 2e-4);
    const std::size_t nc = s.contact_i.size();
    for (std::size_t c = 0; c < nc; ++c) {
      s.normal_force[c] = 1e-3 * (1 + 0.3 * g(rng));
      s.tangential_force[c] = 2e-4 * g(rng);
      s.sliding[c] = g(rng) > 1 ? 1 : 0;
      s.cosserat_i.push_back(0.01 * g(rng));
      s.cosserat_j.push_back(0.01 * g(rng));
      s.rolling.push_back(0.01 * g(rng));
      s.dislocation.push_back(0.01 * g(rng));
      s.sliding_velocity.push_back(0.01 * g(rng));
    }
    out.push_back(std::move(s));
  }
  return out;
}

CoarseGrainResult coarse_grain_fields(const std::vector<dem::Snapshot>& snapshots, const FieldSet& fields) {
  CoarseGrainOptions o;
  o.kernel = KernelType::lucy;
  o.width = 1.2;
  o.bootstrap_replicates = 40;
  o.fields = fields;
  std::vector<std::size_t> all(snapshots.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return coarse_grain(snapshots, all, length, 2.0, o);
}

// Bit for bit (NaN where NaN) for the fields of `selected`; the others empty in `subset`.
void expect_same_selected(const Fields& full, const Fields& subset, const FieldSet& selected,
                          const std::string& where) {
  for (std::size_t f = 0; f < field_count; ++f) {
    const std::string name(field_table[f].name);
    if (!selected[f]) {
      EXPECT_TRUE(subset[f].empty()) << where << " " << name << " computed but not asked for";
      continue;
    }
    ASSERT_EQ(full[f].size(), subset[f].size()) << where << " " << name;
    for (std::size_t k = 0; k < full[f].size(); ++k) {
      if (std::isnan(full[f][k]))
        EXPECT_TRUE(std::isnan(subset[f][k])) << where << " " << name << " node " << k;
      else
        EXPECT_EQ(full[f][k], subset[f][k]) << where << " " << name << " node " << k;
    }
  }
}

std::size_t finite_count(const std::vector<double>& v) {
  std::size_t n = 0;
  for (const double x : v) n += std::isfinite(x) ? 1 : 0;
  return n;
}

// Each field alone, each group, and the selections of docs/accuracy-fe-cg.md.
std::vector<std::string> selections() {
  std::vector<std::string> out = {"velocity_x,strain_rate_xy", "stress_yx,stress_yy,friction_ratio",
                                  "spin,contact_density,temperature_rotational"};
  for (const FieldGroup& g : field_groups) out.emplace_back(g.name);
  for (const FieldInfo& f : field_table) out.emplace_back(f.name);
  return out;
}

TEST(FieldSelection, EverySelectionIsBitIdenticalToTheFullComputation) {
  const std::vector<dem::Snapshot> snapshots = moving_snapshots(6);
  const CoarseGrainResult full = coarse_grain_fields(snapshots, all_fields());
  ASSERT_TRUE(full.has_profile_noise);
  for (std::size_t f = 0; f < field_count; ++f)  // the comparison must see values, not only NaN
    EXPECT_GT(finite_count(full.profile_mean[f]), 0u) << field_table[f].name;
  for (const std::string& list : selections()) {
    SCOPED_TRACE(list);
    const FieldSet selected = parse_field_list(list);
    const CoarseGrainResult r = coarse_grain_fields(snapshots, selected);
    EXPECT_EQ(r.fields, selected);
    expect_same_selected(full.grid_mean, r.grid_mean, selected, "grid mean");
    expect_same_selected(full.profile_mean, r.profile_mean, selected, "profile mean");
    ASSERT_EQ(r.grid_snapshots.size(), snapshots.size());
    for (std::size_t k = 0; k < snapshots.size(); ++k) {
      expect_same_selected(full.grid_snapshots[k], r.grid_snapshots[k], selected, "grid snapshot");
      expect_same_selected(full.profile_snapshots[k], r.profile_snapshots[k], selected, "profile snapshot");
    }
    ASSERT_TRUE(r.has_profile_noise);
    expect_same_selected(full.profile_noise.standard_error, r.profile_noise.standard_error, selected, "noise");
    for (std::size_t f = 0; f < field_count; ++f) {
      if (!selected[f]) continue;
      EXPECT_EQ(full.profile_noise.block_length[f], r.profile_noise.block_length[f]) << field_table[f].name;
      const double a = full.profile_noise.correlation_time[f], b = r.profile_noise.correlation_time[f];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << field_table[f].name << " " << a << " " << b;
    }
  }
}

// The declaration is what derive_fields reads: with every other sum NaN, the field is
// unchanged (a sum read but not declared would turn it NaN, or change it).
TEST(FieldSelection, EachFieldReadsOnlyItsDeclaredSums) {
  const dem::Snapshot s = moving_snapshots(1).front();
  const Kernel kernel(KernelType::gaussian, 1.2, 3);
  const Grid2D grid{length, -1, 11, 40, 24};
  const Profile profile{length, -1, 11, 48};
  const DiskQuantities disks = disk_quantities(s, 2.0);
  const std::vector<ContactQuantities> contacts = contact_quantities(s, length);
  const FieldSums sums[2] = {accumulate(grid, kernel, s, disks, contacts),
                             accumulate(profile, kernel, s, disks, contacts)};
  for (const bool one_dimensional : {false, true}) {
    const FieldSums& all = sums[one_dimensional ? 1 : 0];
    const Fields reference = derive_fields(all, one_dimensional);
    for (std::size_t f = 0; f < field_count; ++f) {
      const SumSet declared = sums_read_by(static_cast<Field>(f));
      FieldSums only = all;
      for (std::size_t k = 0; k < only.nodes; ++k)
        for (std::size_t slot = 0; slot < sum_count; ++slot)
          if (!declared[slot]) only.at(k)[slot] = std::numeric_limits<double>::quiet_NaN();
      FieldSet alone;
      alone.set(f);
      EXPECT_GT(finite_count(reference[f]), 0u) << field_table[f].name;
      expect_same_selected(reference, derive_fields(only, one_dimensional, alone), alone,
                           one_dimensional ? "profile" : "grid");
    }
  }
}

// What sums_needed asks of accumulate: skipping the other groups leaves the needed
// slots bit for bit as they are with every group.
TEST(FieldSelection, SkippedSumGroupsLeaveTheNeededSumsUnchanged) {
  const dem::Snapshot s = moving_snapshots(1).front();
  const Kernel kernel(KernelType::lucy, 1.2);
  const Grid2D grid{length, -1, 11, 40, 24};
  const DiskQuantities disks = disk_quantities(s, 2.0);
  const std::vector<ContactQuantities> contacts = contact_quantities(s, length);
  const FieldSums all = accumulate(grid, kernel, s, disks, contacts);
  for (const std::string& list : selections()) {
    const SumSet needed = sums_needed(parse_field_list(list));
    const SumGroups groups = sum_groups(needed);
    const FieldSums part =
        accumulate(grid, kernel, s, disks, groups.contacts() ? contacts : std::vector<ContactQuantities>{}, groups);
    for (std::size_t k = 0; k < all.nodes; ++k)
      for (std::size_t slot = 0; slot < sum_count; ++slot) {
        if (needed[slot]) {
          ASSERT_EQ(all(k, static_cast<Sum>(slot)), part(k, static_cast<Sum>(slot))) << list;
        }
      }
  }
  // Kinematics alone reads no contact, and skips the line integrals.
  const SumGroups kinematics = sum_groups(sums_needed(parse_field_list("kinematics")));
  EXPECT_FALSE(kinematics.contacts());
  EXPECT_FALSE(kinematics.contact_lines);
  EXPECT_FALSE(needs_contacts(parse_field_list("kinematics,spin,temperature")));
  EXPECT_TRUE(needs_contacts(parse_field_list("velocity_x,stress_yy")));
  EXPECT_TRUE(needs_contacts(parse_field_list("cosserat_rotation_contacts")));
}

TEST(FieldSelection, NamesAndGroupsParseUnknownNamesAreRefused) {
  const FieldSet a = parse_field_list("velocity_x,stress");
  EXPECT_TRUE(a[static_cast<std::size_t>(Field::velocity_x)]);
  EXPECT_FALSE(a[static_cast<std::size_t>(Field::velocity_y)]);
  for (auto f = static_cast<std::size_t>(Field::stress_xx); f <= static_cast<std::size_t>(Field::friction_ratio); ++f)
    EXPECT_TRUE(a[f]) << field_table[f].name;
  EXPECT_EQ(a.count(), 1u + 9u);
  EXPECT_EQ(parse_field_list("all"), all_fields());
  EXPECT_EQ(parse_field_list(field_list(a)), a);
  FieldSet groups;
  for (const FieldGroup& g : field_groups) groups |= parse_field_list(g.name);
  EXPECT_EQ(groups, all_fields()) << "the groups cover every field";
  for (const std::string bad : {"velocity", "velocity_x,,spin", "", "Spin"}) {
    try {
      parse_field_list(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.kind(), "option");
      EXPECT_EQ(e.name(), "fields");
      EXPECT_NE(e.allowed().find("kinematics"), std::string::npos) << e.what();
      EXPECT_NE(e.allowed().find("cosserat_rotation_antithetic"), std::string::npos) << e.what();
    }
  }
}

TEST(FieldSelection, CommandLineNamesTheFlagTheValueAndTheAllowedNames) {
  const auto dir = fresh_directory("selection_bad");
  const auto file = dir / "run.h5";
  write_minimal_run_file(file, moving_snapshots(2), length, "", 2);
  const CommandResult r = run_cg({file.string(), "--window", "0:1", "--fields", "velocity_x,vorticity"});
  EXPECT_EQ(r.code, 2) << r.err;
  for (const std::string w : {"--fields 'velocity_x,vorticity'", "unknown name 'vorticity'", "kinematics", "spin"})
    EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
}

TEST(FieldSelection, TheFileHoldsOnlyTheSelectionAndRecordsIt) {
  const auto dir = fresh_directory("selection_file");
  const std::vector<dem::Snapshot> snapshots = moving_snapshots(3);
  const FieldSet selected = parse_field_list("kinematics,stress_yy");
  const CoarseGrainResult r = coarse_grain_fields(snapshots, selected);
  write_fields_file(dir / "fields.h5", r, "run.h5", "test-run", "gouge cg run.h5 --fields kinematics,stress_yy");
  {
    const io::Hdf5Object file = io::open_file_read(dir / "fields.h5");
    EXPECT_EQ(file.attribute_string("fields"), field_list(selected));
    for (const std::string group : {"mean/", "profile/", "profile_error/", "snapshots/000002/"}) {
      EXPECT_TRUE(file.exists(group + "velocity_x")) << group;
      EXPECT_TRUE(file.exists(group + "stress_yy")) << group;
      EXPECT_FALSE(file.exists(group + "spin")) << group;
      EXPECT_FALSE(file.exists(group + "stress_xx")) << group;
    }
  }
  const FieldsFile f = read_fields_file(dir / "fields.h5", true);
  EXPECT_EQ(f.fields, selected);
  expect_same_selected(r.profile_mean, f.profile_mean, selected, "read back");
  expect_same_selected(r.grid_snapshots[2], f.grid_snapshots[2], selected, "read back snapshot");
  EXPECT_NO_THROW(require_fields(f, {Field::velocity_x, Field::stress_yy}, "fields.h5", "gouge compare"));
  try {
    require_fields(f, {Field::velocity_x, Field::spin, Field::cosserat_rotation}, "fields.h5", "gouge calibrate");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    const std::string m = e.what();
    for (const std::string w : {"fields.h5", "lacks the fields spin,cosserat_rotation", "gouge calibrate",
                                "rerun gouge cg with --fields", "without --fields"})
      EXPECT_NE(m.find(w), std::string::npos) << "missing '" << w << "' in: " << m;
  }
}

}  // namespace
}  // namespace gouge::testing
