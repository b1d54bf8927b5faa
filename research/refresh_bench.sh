#!/usr/bin/env bash
# Run the shipped bench spec on 2 local workers and keep its data files under docs/results/bench/ (the docs' bench
# page includes them) and its figures as docs/bench-*.png. Takes about 5 min of CPU on each of 2 idle cores (a
# loaded machine's wall time is longer: wall.md says what it took). .venv/bin/... must exist (the README's install).
# AFOFC=path/to/afofc to use another install. With a folder (research/refresh_bench.sh results/bench-partial), resume there instead of starting afresh.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results/bench}"
[ $# -gt 0 ] || rm -rf "$out"
command="${AFOFC:-.venv/bin/afofc} bench specs/bench/default.yaml --out $out --workers 2"
echo "+ $command"
start=$(date +%s)
$command
wall=$(( $(date +%s) - start ))
rm -rf docs/results/bench
mkdir -p docs/results/bench
cp "$out"/{bench.csv,bench.yaml,summary.csv,summary.md,failures.txt} docs/results/bench/
for figure in success rms chatter rate; do cp "$out/$figure.png" "docs/bench-$figure.png"; done
load=$(cut -d' ' -f1-3 /proc/loadavg)
cpu=$(python3 -c "import csv, sys; c = [float(r['cpu_s']) for r in csv.DictReader(open(sys.argv[1])) if r['cpu_s']]; \
print(f'{len(c)} runs, {sum(c) / len(c):.2f} s of CPU a run on the mean, {sum(c) / 2 / 60:.1f} min on 2 idle cores')" \
"$out/bench.csv")
echo "The last refresh (\`research/refresh_bench.sh\`): $cpu; its last call took ${wall} s of wall time on 2 workers \
(the machine's load average at its end: $load)." > docs/results/bench/wall.md
