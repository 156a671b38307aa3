#!/usr/bin/env bash
# npm test's check of docs/sharding.md's GNU parallel line: runs that line as the doc
# writes it (read from the doc, so the doc cannot drift from what is tested), merges
# the shards with the doc's merge line, and compares the merged grid.csv and
# heatmap.svg with the same sweep run without --shard, byte for byte.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v parallel >/dev/null || { echo "GNU parallel is missing: run 'bash scripts/setup.sh --parallel'" >&2; exit 1; }
doc=docs/sharding.md
line=$(grep -m1 '^parallel ' "$doc") || { echo "$doc has no line starting 'parallel '" >&2; exit 1; }
merge=$(grep -m1 '^els merge ' "$doc") || { echo "$doc has no line starting 'els merge '" >&2; exit 1; }
# The sweep itself: the parallel line's command up to --shard, run once unsharded.
sweep=$(sed -e 's/^parallel --jobs [0-9]* //' -e 's/ --shard auto.*$//' <<<"$line")
[[ "$sweep" == "els sweep "* ]] || { echo "$doc's parallel line does not run 'els sweep …': $line" >&2; exit 1; }
repo=$PWD
[ -x target/release/els ] || { echo "target/release/els is missing: run 'cargo build --release --bin els'" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export PATH="$repo/target/release:$PATH"
cd "$work"
ln -s "$repo/scenarios" scenarios
bash -c "$sweep --out whole" >/dev/null
bash -c "$line" >/dev/null
bash -c "$merge" >/dev/null
for f in grid.csv heatmap.svg; do
  cmp whole/$f sweep/$f || { echo "the merged $f differs from the unsharded run's" >&2; exit 1; }
done
echo "docs/sharding.md's GNU parallel line: $(ls -d shard-* | wc -l) shards merged = the unsharded sweep (grid.csv, heatmap.svg)"
