#!/usr/bin/env bash
# Runs `edwards reproduce --quick` into a fresh directory and checks its contract: exit 0, every
# stage file and its summary, the run's summary.json, the six figures, the report in Markdown and
# HTML, and (check_report.py) that summary.json and the report hold the numbers of the stage files.
# Usage: check_reproduce.sh EDWARDS_BINARY OUTPUT_DIR SOURCE_DIR
set -euo pipefail
bin=$1 out=$2 root=$3
rm -rf "$out"
EDWARDS_ROOT="$root" "$bin" reproduce --quick -d "$out"
for f in packing.h5 fdt_frictionless.h5 fdt_frictional.h5 anneal.h5 timings.json summary.json packing.summary.json \
  fdt_frictionless.summary.json fdt_frictional.summary.json anneal.summary.json report.md report.html \
  fdt_frictionless_fig1.png fdt_frictionless_fig2.png fdt_frictional_fig1.png fdt_frictional_fig2.png \
  anneal_fig3.png anneal_scan.png population.h5 population.summary.json population_fig3.png \
  exchange.h5 exchange.summary.json exchange_fig3.png shear_frames.h5 shear_frames.summary.json pooled.h5 \
  pooled.summary.json \
  rate_sweep/sweep.h5 rate_sweep/sweep.summary.json rate_sweep.png; do
  [ -s "$out/$f" ] || { echo "check_reproduce: $out/$f missing or empty" >&2; exit 1; }
done
"$root/scripts/python.sh" "$(dirname "$0")/check_report.py" "$out"
