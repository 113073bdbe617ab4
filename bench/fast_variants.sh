#!/usr/bin/env bash
# What a heap's cheaper settings change (the time step as a share of the Rayleigh time, the
# particles' shear modulus, the feed rate, the settled criterion), against the run-to-run
# scatter of the same heap over seeds: one study of one heap scenario and its variants, each
# with N seeds, ratios against the unchanged heap.
#   bench/fast_variants.sh SCENARIO OUT_DIR [REPLICAS] [JOBS]
# SCENARIO is a complete heap scenario (e.g. the reduced study's calibrated sphere heap,
# runs/ROLLING-r1/scenario.toml of `segheap study assets/studies/paper-reduced.toml`).
# Particle materials are those with a shear modulus below 50 MPa (walls keep theirs).
# Resumable (it is a study): run the same command again after an interruption.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scenario=${1:?usage: fast_variants.sh SCENARIO OUT_DIR [REPLICAS] [JOBS]}
out=${2:?usage: fast_variants.sh SCENARIO OUT_DIR [REPLICAS] [JOBS]}
replicas=${3:-2}
jobs=${4:-1}
segheap=${SEGHEAP:-$root/build/segheap}
mkdir -p "$out/scenarios"

# each variant: the scenario with one kind of line changed (python: numbers compared, not text)
python3 - "$scenario" "$out/scenarios" <<'PY'
import re, sys
src, out = sys.argv[1], sys.argv[2]
text = open(src).read()
def sub(pattern, fn):
    return re.sub(pattern, lambda m: fn(m), text, flags=re.M)
def shear(g):
    # particle materials only: walls (Perspex, steel) have moduli far above 50 MPa
    return sub(r"^(shear_modulus = )([0-9.eE+-]+)$", lambda m: m.group(1) + (repr(g) if float(m.group(2)) < 50e6 else m.group(2)))
variants = {
    "BASE": text,
    "DT30": sub(r"^rayleigh_fraction = .*$", lambda m: "rayleigh_fraction = 0.3"),
    "DT40": sub(r"^rayleigh_fraction = .*$", lambda m: "rayleigh_fraction = 0.4"),
    "G5": shear(5e6), "G2": shear(2e6), "G1": shear(1e6),
    "FEED2": sub(r"^(rate = )([0-9.eE+-]+)$", lambda m: m.group(1) + repr(2 * float(m.group(2)))),
    "SETTLED10": sub(r"kinetic_energy_per_body = [0-9.eE+-]+", lambda m: "kinetic_energy_per_body = 1e-8"),
}
for name, body in variants.items():
    if name != "BASE" and body == text:
        sys.exit(f"fast_variants.sh: {src}: the {name} variant changes nothing (no such line)")
    open(f"{out}/{name}.toml", "w").write(body)
PY

cat > "$out/variants.toml" <<TOML
# The heap $(basename "$scenario") and cheaper variants of it (bench/fast_variants.sh)
name = "fast-variants"
scale = 1.0
replicas = $replicas
$(for m in BASE DT30 DT40 G5 G2 G1 FEED2 SETTLED10; do
  printf '[[model]]\nname = "%s"\nscenario = "scenarios/%s.toml"\n' "$m" "$m"
  [ "$m" = BASE ] || printf 'reference = "BASE"\n'
done)
[analysis]
bin_mm = 5
min_coverage = 0.9
realisations = 100
px_per_mm = 10
layers = ["front:0:2", "middle:7:9"]
TOML
"$segheap" study "$out/variants.toml" --out "$out/study" --jobs "$jobs" --threads 1
