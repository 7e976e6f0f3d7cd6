#!/usr/bin/env bash
# Install Deform into a fresh prefix, build an application against the installed package,
# run it, and load the installed plugin and Python package from their install locations.
# Usage: run_downstream.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }

cmake -S "$source/app" -B "$work/app" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work.configure.log" 2>&1 || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/app" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
"$work/app/deform_downstream"

plugin_dir=$(dirname "$(find "$prefix" -name Deform.so -path '*plugins*' | head -n 1)")
python_dir=$(dirname "$(dirname "$(find "$prefix" -name __init__.py -path '*/deform/*' | head -n 1)")")
[ -d "$plugin_dir" ] && [ -d "$python_dir" ] || { echo "FAILED: plugin or package not installed"; exit 1; }
PV_PLUGIN_PATH="$plugin_dir" PYTHONPATH="$python_dir" pvpython "$source/installed_plugin.py" "$prefix"
