# What the study scripts share (transfer_test.sh, bending_study.sh, width_height_study.sh):
# source it from the repository root, with $gouge the binary to run.

# study_setup 1|0: the README's set-up and build, unless the script was given --no-setup.
study_setup() {
  if [ "$1" = 1 ]; then
    bash scripts/setup.sh
    bash scripts/build.sh
  fi
}

# run_finished DIR: DIR/run.h5 is a run that finished.
run_finished() {
  [ "$(/usr/bin/python3 scripts/attribute.py "$1/run.h5" /summary@status 2>/dev/null || true)" = finished ]
}

# dem_run DIR SCENE ARGS...: a DEM run of SCENE into DIR, its log DIR.log; skipped when
# finished, resumed from its checkpoint when it was cut short.
dem_run() {
  local dir=$1 scene=$2
  shift 2
  if run_finished "$dir"; then return 0; fi
  local resume=()
  if [ -f "$dir/checkpoint.h5" ]; then resume=(--resume); fi
  echo "$(basename "$0" .sh): DEM run $dir (log $dir.log)"
  "$gouge" dem "$scene" --output "$dir" "${resume[@]}" "$@" > "$dir.log"
}
