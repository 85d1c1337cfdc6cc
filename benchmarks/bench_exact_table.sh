#!/usr/bin/env bash
# Where exact pieces stand (issue 9): every pair of ../shared/data and tests/data/repair decomposed
# by the CLI at its default resolution with --skin exact --keep-open (the cut pieces as they
# are), --skin exact (cut pieces that do not close merged with the pieces they meet there) and
# --skin auto; one Markdown row per pair: cut pieces, closed balls as cut, pieces and balls once
# merged, the volume error, skin fragments with no inside cell, and what auto writes. Pairs
# whose files are absent are skipped.
#   benchmarks/bench_exact_table.sh [POLYFAB_CLI]   (default build/tools/polyfab)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-build/tools/polyfab}
shared=${POLYFAB_SHARED_DATA:-../shared/data}
repair=tests/data/repair
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
row() {
  local name=$1 model=$2 polycube=$3
  [[ -f $model && -f $polycube ]] || { echo "| $name | absent | | | | | |"; return; }
  "$cli" decompose "$model" "$polycube" -o "$out/$name-cut" --skin exact --keep-open -q \
    --no-timings >/dev/null
  for skin in exact auto; do
    "$cli" decompose "$model" "$polycube" -o "$out/$name-$skin" --skin $skin -q --no-timings \
      >/dev/null
  done
  python3 - "$name" "$out/$name-cut/report.json" "$out/$name-exact/report.json" \
    "$out/$name-auto/report.json" <<'PY'
import json, sys
c, e, a = (json.load(open(p)) for p in sys.argv[2:5])
t = e["totals"]
print(f"| {sys.argv[1]} | {len(c['pieces'])} | {c['totals']['balls']}/{len(c['pieces'])} | "
      f"{t['balls']}/{len(e['pieces'])} | {t['volume_error']:.1e} | "
      f"{t['exact']['unlabelled_fragments']} | {a['totals']['skin']} |")
PY
}
echo "| pair | cut pieces | balls as cut | exact pieces: balls | volume error | unlabelled fragments | auto writes |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
c=$shared/cherchi2016
h=$shared/huang2014
row cherchi-bunny "$c/bunny/model_out.mesh" "$c/bunny/polycube_out.mesh"
row cherchi-hand "$c/hand/model_out.mesh" "$c/hand/polycube_out.mesh"
row cherchi-asm_in "$c/asm/model_in.mesh" "$c/asm/polycube_in.mesh"
row cherchi-asm_out "$c/asm/model_out.mesh" "$c/asm/polycube_out.mesh"
row kitty-tet "$h/kitty-tet/orig.tet.vtk" "$h/kitty-tet/polycube.tet.vtk"
row fandisk "$h/fandisk/orig.obj" "$h/fandisk/polycube.obj"
row kitty "$h/kitty/orig.obj" "$h/kitty/polycube.obj"
row rockerArm "$h/rockerArm/orig.obj" "$h/rockerArm/polycube.obj"
for p in folded inverted touching trailing; do
  row "repair-$p" "$repair/${p}_model.vtk" "$repair/${p}_polycube.vtk"
done
