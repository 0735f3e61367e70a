#pragma once
namespace gouge::apps {
// `gouge export-lammps SCENE.prm [--output DIR]`: the scene's shear stage as a LAMMPS deck.
// `gouge import-lammps DIR [--output RUN_DIR]`: that deck's LAMMPS output as a run.h5.
// argv[0] is the command's name (docs/lammps.md).
int export_lammps_main(int argc, char** argv);
int import_lammps_main(int argc, char** argv);
}  // namespace gouge::apps
