// The FE profiles: one table of names, in enum order, and the doc generated from it.
#include "continuum/fe_records.hpp"
#include "continuum/profile_fields.hpp"
#include "doc_section.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <stdexcept>

using namespace gouge::continuum;

TEST(ProfileFields, EveryNameFindsItsProfileOnce) {
  std::set<std::string_view> names;
  for (const auto& p : profile_table) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " twice";
    ASSERT_TRUE(profile_by_name(p.name).has_value()) << p.name;
    EXPECT_EQ(*profile_by_name(p.name), p.id) << p.name;
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.meaning.empty()) << p.name;
  }
  EXPECT_FALSE(profile_by_name("stress").has_value());
}

TEST(ProfileFields, ProfilesByNameAndByEnumAreTheSameData) {
  Profiles p;
  for (const auto& info : profile_table) p[info.id] = {double(profile_index(info.id))};
  EXPECT_EQ(&p.get("cosserat_rotation"), &p[Profile::cosserat_rotation]);
  EXPECT_EQ(p.get("plastic_strain_increment").at(0), double(n_profiles - 1));
  EXPECT_THROW(p.get("plastic_strain_incremnet"), std::out_of_range);
}

TEST(ProfileFields, DocTableIsCurrent) {
  const char* source = std::getenv("GOUGE_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "GOUGE_SOURCE_DIR is set by CTest";
  const std::string doc = std::string(source) + "/docs/data-format-fe.md";
  const auto section =
      gouge::testing::section_of(gouge::testing::read_text(doc), gouge::testing::profile_table_section);
  ASSERT_TRUE(section.has_value()) << doc << " lacks the markers " << gouge::testing::profile_table_section.begin;
  EXPECT_EQ(*section, profile_table_markdown())
      << "regenerate: BUILD/tests/continuum/print_fe_profile_table docs/data-format-fe.md (BUILD: the build folder)";
}
