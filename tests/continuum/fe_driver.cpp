// Stand-in for `gouge fe` (apps/gouge.cpp calls the same function): lets the
// continuum tests exercise the command line without the DEM build.
#include <string>
#include <vector>

#include "apps/fe_command.hpp"

int main(int argc, char** argv) {
  std::string fe = "fe";
  std::vector<char*> args = {fe.data()};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  return gouge::apps::fe_main(argc, args.data());
}
