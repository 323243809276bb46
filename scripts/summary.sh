#!/usr/bin/env bash
# Prints where a pipeline run's outputs are, and the evaluation table when there is one.
set -euo pipefail
out=${1:?usage: summary.sh OUT}
echo
echo "radioslam outputs in $out:"
for d in parsed radio lidar map eval; do
  [ -d "$out/$d" ] && printf '  %-8s %s\n' "$d" "$(ls "$out/$d" | tr '\n' ' ')"
done
if grep -qs "no ground truth" "$out/.done/evaluate.d"; then
  echo
  echo "no evaluation: the campaign has no ground truth"
elif [ -f "$out/eval/table.md" ]; then
  echo
  cat "$out/eval/table.md"
fi
