// The field table and the field-group table of docs/homogenization.md are the ones generated
// from field_table and field_groups.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "homogenization/fields.hpp"

namespace gouge::testing {
namespace {

// The text of docs/homogenization.md between `begin_marker`'s line and `end_marker`.
void expect_table_between_markers(const std::string& begin_marker, const std::string& end_marker,
                                  const std::string& generated, const std::string& how) {
  const char* source = std::getenv("GOUGE_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "CTest sets GOUGE_SOURCE_DIR";
  std::ifstream in(std::string(source) + "/docs/homogenization.md");
  ASSERT_TRUE(in) << "cannot read docs/homogenization.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const auto begin = doc.find(begin_marker), end = doc.find(end_marker);
  ASSERT_NE(begin, std::string::npos) << "the opening marker '" << begin_marker << "' is missing";
  ASSERT_NE(end, std::string::npos) << "the closing marker '" << end_marker << "' is missing";
  const auto table_start = doc.find('\n', begin) + 1;
  EXPECT_EQ(doc.substr(table_start, end - table_start), generated)
      << "regenerate the table between the markers of docs/homogenization.md " << how;
}

TEST(CgDocs, FieldTableIsCurrent) {
  expect_table_between_markers("<!-- field table:", "<!-- end of field table -->",
                               homogenization::field_table_markdown(),
                               "from field_table (homogenization::field_table_markdown(), e.g. print it from a test)");
}

TEST(CgDocs, FieldGroupTableIsCurrent) {
  expect_table_between_markers("<!-- field groups:", "<!-- end of field groups -->",
                               homogenization::field_groups_markdown(),
                               "from field_groups (homogenization::field_groups_markdown())");
}

TEST(CgFields, NamesAreTheEnumeratorsInOrder) {
  using homogenization::Field;
  EXPECT_EQ(homogenization::field_name(Field::solid_fraction), "solid_fraction");
  EXPECT_EQ(homogenization::field_name(Field::temperature_rotational), "temperature_rotational");
  EXPECT_EQ(homogenization::field_index("cosserat_rotation"), static_cast<std::size_t>(Field::cosserat_rotation));
  EXPECT_EQ(homogenization::field_index("no_such_field"), homogenization::field_count);
}

}  // namespace
}  // namespace gouge::testing
