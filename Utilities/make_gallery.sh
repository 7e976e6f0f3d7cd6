#!/usr/bin/env bash
# Makes the README's gallery: each example state loaded in the real ParaView GUI under
# xvfb-run, its view saved as Documentation/gallery/STATE.png (800x600).
# Usage: bash Utilities/make_gallery.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
out="Documentation/gallery"
mkdir -p "$out"
for state in Data/Examples/*.py; do
  DEFORM_PLUGIN="$PWD/$build/lib/paraview-5.11/plugins/Deform/Deform.so" \
  DEFORM_STATE="$state" DEFORM_GALLERY="$out" \
  PYTHONPATH="$PWD/$build/lib/python3/dist-packages" \
    xvfb-run -a -s "-screen 0 1280x1024x24" paraview --script=Utilities/gallery.py --exit 2>&1 |
    grep -E "state loaded|FAILED|ERR\||WARN\||Traceback" || true
done
