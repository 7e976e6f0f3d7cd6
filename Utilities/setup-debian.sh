#!/usr/bin/env bash
# Installs every Debian 12 package Deform needs to build, test and run its demo.
# Safe to run again: apt-get skips what is already installed.
set -euo pipefail

packages=(
  # ParaView 5.11 and the development files its CMake config looks for (see PLATFORM.md)
  paraview paraview-dev python3-paraview
  qtbase5-dev libqt5svg5-dev qttools5-dev libqt5opengl5-dev libqt5x11extras5-dev
  qtxmlpatterns5-dev-tools libqt5xmlpatterns5-dev
  libhdf5-openmpi-dev libnetcdf-dev libgdal-dev libfreetype-dev libglew-dev libgl2ps-dev
  libexpat1-dev libjpeg-dev libpng-dev libtiff-dev liblz4-dev liblzma-dev libxml2-dev
  libdouble-conversion-dev libutfcpp-dev libtheora-dev libogg-dev libavcodec-dev
  libavformat-dev libavutil-dev libswscale-dev libopenmpi-dev openmpi-bin libboost-dev
  libx11-dev libgl-dev zlib1g-dev
  # Build tools and the math core
  cmake ninja-build g++ libeigen3-dev libgtest-dev
  # The portable CI build (Clang, no SIMD paths)
  clang
  # LAPACK for the dense RBF fit (OpenBLAS: blocked and threaded)
  libopenblas-dev
  # CHOLMOD: the supernodal sparse Cholesky of skinning weights and harmonic coordinates
  libsuitesparse-dev
  # The Cage Builder wraps and simplifies with CGAL (optional, GPL-3.0-or-later)
  libcgal-dev
  # Harmonic cage coordinates mesh the cage interior with TetGen (optional, AGPL-3.0)
  libtet1.5-dev
  # Tests: Python, GUI under a virtual screen; gmsh makes the mesh-morphing example's mesh
  python3-numpy python3-pytest xvfb xauth gmsh
  # Real meshes for the demo (the armadillo), from CGAL's demo data
  libcgal-demo
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
