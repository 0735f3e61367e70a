#!/usr/bin/env bash
# Installs what Gouge needs on Debian 12 (as root), skipping what is already there.
set -euo pipefail

packages=(cmake make g++ pkg-config
          libdeal.ii-dev libeigen3-dev liblapack-dev libvtk9-dev libhdf5-openmpi-dev
          libgtest-dev libgmock-dev libbenchmark-dev libceres-dev
          python3-matplotlib python3-h5py python3-numpy
          lammps)  # the other engine of gouge export-lammps / import-lammps (docs/lammps.md)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends \
    -o Dpkg::Options::=--force-unsafe-io "${missing[@]}" >/dev/null
fi
