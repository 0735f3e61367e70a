// Prints the profiles table of docs/data-format-fe.md from the code's table
// (continuum/profile_fields.hpp); with the document's path, rewrites the
// table there in place:
//   BUILD/tests/continuum/print_fe_profile_table docs/data-format-fe.md
#include "continuum/profile_fields.hpp"
#include "doc_section.hpp"

#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  const std::string table = gouge::continuum::profile_table_markdown();
  if (argc < 2) {
    std::cout << table;
    return 0;
  }
  const auto updated =
      gouge::testing::with_section(gouge::testing::read_text(argv[1]), gouge::testing::profile_table_section, table);
  if (!updated) {
    std::cerr << argv[1] << ": markers of the profiles table not found:\n  "
              << gouge::testing::profile_table_section.begin << "\n  " << gouge::testing::profile_table_section.end
              << "\n";
    return 1;
  }
  std::ofstream(argv[1]) << *updated;
  return 0;
}
