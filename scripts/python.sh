#!/usr/bin/env bash
# Runs the first python3 that has h5py, numpy and matplotlib (Debian's /usr/bin/python3 first:
# the python3 first on PATH may be an interpreter without Debian's packages).
for py in /usr/bin/python3 python3; do
  if "$py" -c "import h5py, numpy, matplotlib" 2>/dev/null; then exec "$py" "$@"; fi
done
echo "python.sh: no python3 with h5py, numpy and matplotlib; run scripts/setup.sh" >&2
exit 1
