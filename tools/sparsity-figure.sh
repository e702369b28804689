#!/usr/bin/env bash
# Regenerates docs/sparsity.png and its data (docs/sparsity/*.json): the sparsity signature of
# the real CT volumes (../shared/data, see its README) and of the phantoms, per preset, at
# n = 8 and 64, 12 views, 512 x 512. About 6 minutes on 2 cores with a cold cache.
set -euo pipefail
cd "$(dirname "$0")/.."
prog=${SORTLAST:-build/sortlast}
out=docs/sparsity
mkdir -p "$out"
if [ ! -d ../shared/data ]; then
  echo "sparsity-figure: ../shared/data is absent: the real CT signatures cannot be measured" >&2
  exit 1
fi
run() { # scenario preset name
  "$prog" sparsity "scenarios/$1.toml" --n 8,64 --transfer-function "$2" --json "$out/$3.json"
}
run cranium-ct ct-bone cranium-ct_ct-bone
run cranium-ct ct-vessels-bone cranium-ct_ct-vessels-bone
run chest-ct ct-vessels-bone chest-ct_ct-vessels-bone
run table2 ct-vessels-bone belly-v3_ct-vessels-bone
run table2 ct-bone belly-v3_ct-bone
run skull-v3 ct-bone skull-v3_ct-bone
"$prog" sparsity scenarios/skull.toml --n 8,64 --json "$out/skull-v2_default.json"
sed 's/^volume = "belly-v3"/volume = "belly"/; /^transfer_function = /d' scenarios/table2.toml \
  > scenarios/.sparsity-belly-v2.toml
"$prog" sparsity scenarios/.sparsity-belly-v2.toml --n 8,64 --json "$out/belly-v2_default.json"
rm -f scenarios/.sparsity-belly-v2.toml
/usr/bin/python3 tools/plot.py sparsity \
  "$out/cranium-ct_ct-bone.json=head CT, ct-bone" \
  "$out/cranium-ct_ct-vessels-bone.json=head CT, ct-vessels-bone" \
  "$out/chest-ct_ct-vessels-bone.json=chest CT, ct-vessels-bone" \
  "$out/belly-v3_ct-vessels-bone.json=belly-v3, ct-vessels-bone (Table 2)" \
  "$out/belly-v3_ct-bone.json=belly-v3, ct-bone" \
  "$out/skull-v3_ct-bone.json=skull-v3, ct-bone" \
  "$out/belly-v2_default.json=belly (v2, solid)" \
  "$out/skull-v2_default.json=skull (v2, solid)" \
  --n 64 --png docs/sparsity.png
