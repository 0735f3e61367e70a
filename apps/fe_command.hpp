#pragma once
// `gouge fe SCENE.prm [--output DIR] [--set 'Section/Entry=value']...` and
// `gouge fe --print-parameters`. argv[0] is "fe". Creates MPI (and PETSc) itself.
// Exit codes of apps/command_line.hpp: 3 when the load stepping stopped early.
namespace gouge::apps {

int fe_main(int argc, char** argv);

}  // namespace gouge::apps
