#!/usr/bin/env bash
# Regenerates docs/figures/sparsity.png and its data (docs/sparsity/*.json): the sparsity signature of
# the real CT volumes (../shared/data, see its README) and of the phantoms, per preset, at
# n = 8 and 64, 12 views, 512 x 512. About 10 minutes on 2 cores with a cold cache. The phantom's
# zoom-1 lines use Table 2's volume at the whole-box framing (zoom and elevation unset), beside the
# Table 2 scene itself (zoom 4, elevation 30, ct-soft-tissue: docs/scene-identification.md).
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
# Table 2's volume at the whole-box framing, as the real volumes' scenarios frame theirs
sed -e '/^zoom = /d' -e 's/^elevation_deg = .*/elevation_deg = 0.0/' scenarios/table2.toml \
  > scenarios/.sparsity-belly-v3-zoom1.toml
trap 'rm -f scenarios/.sparsity-belly-v3-zoom1.toml scenarios/.sparsity-belly-v2.toml' EXIT
run cranium-ct ct-bone cranium-ct_ct-bone
run cranium-ct ct-vessels-bone cranium-ct_ct-vessels-bone
run chest-ct ct-vessels-bone chest-ct_ct-vessels-bone
run cranium-ct ct-soft-tissue cranium-ct_ct-soft-tissue
run chest-ct ct-soft-tissue chest-ct_ct-soft-tissue
run .sparsity-belly-v3-zoom1 ct-vessels-bone belly-v3_ct-vessels-bone
run .sparsity-belly-v3-zoom1 ct-bone belly-v3_ct-bone
run .sparsity-belly-v3-zoom1 ct-soft-tissue belly-v3_ct-soft-tissue
run table2 ct-soft-tissue belly-v3-zoom4-e30_ct-soft-tissue
run skull-v3 ct-bone skull-v3_ct-bone
"$prog" sparsity scenarios/skull.toml --n 8,64 --json "$out/skull-v2_default.json"
sed 's/^volume = "belly-v3"/volume = "belly"/; /^transfer_function = /d' \
  scenarios/.sparsity-belly-v3-zoom1.toml > scenarios/.sparsity-belly-v2.toml
"$prog" sparsity scenarios/.sparsity-belly-v2.toml --n 8,64 --json "$out/belly-v2_default.json"
rm -f scenarios/.sparsity-belly-v2.toml
/usr/bin/python3 tools/plot.py sparsity \
  "$out/cranium-ct_ct-bone.json=head CT, ct-bone" \
  "$out/cranium-ct_ct-vessels-bone.json=head CT, ct-vessels-bone" \
  "$out/chest-ct_ct-vessels-bone.json=chest CT, ct-vessels-bone" \
  "$out/cranium-ct_ct-soft-tissue.json=head CT, ct-soft-tissue" \
  "$out/chest-ct_ct-soft-tissue.json=chest CT, ct-soft-tissue" \
  "$out/belly-v3-zoom4-e30_ct-soft-tissue.json=belly-v3 zoom 4 e30, ct-soft-tissue (Table 2)" \
  "$out/belly-v3_ct-soft-tissue.json=belly-v3, ct-soft-tissue" \
  "$out/belly-v3_ct-vessels-bone.json=belly-v3, ct-vessels-bone" \
  "$out/belly-v3_ct-bone.json=belly-v3, ct-bone" \
  "$out/skull-v3_ct-bone.json=skull-v3, ct-bone" \
  "$out/belly-v2_default.json=belly (v2, solid)" \
  "$out/skull-v2_default.json=skull (v2, solid)" \
  --n 64 --png docs/figures/sparsity.png
