#!/usr/bin/env bash
# Run the shipped tune specs on 2 local workers and keep their data files under docs/results/tune/ (the docs'
# tune table is made from them). Takes tens of minutes: .venv/bin/... must exist (the README's install).
# AFOFC=path/to/afofc to use another install (as research/refresh_bench.sh takes it).
set -euo pipefail
cd "$(dirname "$0")/.."
# With names (e.g. `research/refresh_tunes.sh panda xarm7`), only those specs.
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(two-link-output-feedback two-link-robust two-link-robust-smooth two-link-sensors two-link-scaled-sensors ur3 ur10 panda xarm7 z1 so100)
for name in "${names[@]}"; do
  out="results/tune-$name"
  rm -rf "$out"
  command="${AFOFC:-.venv/bin/afofc} tune specs/tune/$name.yaml --out $out --workers 2"
  echo "+ $command"
  $command
  rm -rf "docs/results/tune/$name"
  mkdir -p "docs/results/tune/$name"
  cp "$out"/{trials.csv,tune.yaml,calls.json} "docs/results/tune/$name/"
  # A tune whose every trial is infeasible writes no best.yaml (its trials.csv says why).
  [ ! -f "$out/best.yaml" ] || cp "$out/best.yaml" "docs/results/tune/$name/"
  echo "afofc tune specs/tune/$name.yaml --out F --workers 2" > "docs/results/tune/$name/command.txt"
done
