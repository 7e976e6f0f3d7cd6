#!/bin/sh
# Runs a command and passes only if it exits 0, prints the pass line $1, and prints no
# VTK warning or error and no Python traceback (ParaView's GUI exits 0 after a script's
# exception, and a pass regular expression alone would ignore a crash after the line).
# Usage: run_requiring.sh "PASS LINE" command [arguments...]
pass="$1"
shift
log=$(mktemp)
"$@" > "$log" 2>&1
rc=$?
cat "$log"
if [ "$rc" -ne 0 ]; then
  echo "run_requiring: exit code $rc"
  rm -f "$log"
  exit 1
fi
if ! grep -q -F "$pass" "$log"; then
  echo "run_requiring: no line '$pass'"
  rm -f "$log"
  exit 1
fi
if grep -q -E 'WARN\||ERR\||Warning: In |ERROR: In |Traceback' "$log"; then
  echo "run_requiring: a warning, an error or a traceback was printed"
  rm -f "$log"
  exit 1
fi
rm -f "$log"
