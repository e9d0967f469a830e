#!/bin/sh
# time_sampler_test.sh SAMPLER TRAVERSAL_STATS TIME_PROFILE PYTHON SCENE OUT_DIR
# Runs kdpack-traversal-stats under the time sampler and fails unless the profile has samples
# and the most sampled functions include a kdpack traversal with a real share of them.
set -eu
samples="$6/time-sampler-test.txt"
rm -f "$samples"
KDPACK_SAMPLE_OUT="$samples" KDPACK_SAMPLE_US=50 LD_PRELOAD="$1" \
    "$2" --size 64 --reps 3 "$5" > /dev/null
test -s "$samples" || { echo "no samples written to $samples"; exit 1; }
"$4" "$3" functions "$2" "$samples" --top 5 > "$6/time-sampler-test-profile.txt"
cat "$6/time-sampler-test-profile.txt"
# Lines: "<percent> % <count>  <function>"; the first line is "<total> samples".
awk 'NR == 1 { total = $1 }
     NR > 1 && /kdpack::/ && /travers/ && $3 >= 20 { found = 1 }
     END {
         if (total < 100) { print "only " total " samples"; exit 1 }
         if (!found) { print "no kdpack traversal among the top functions"; exit 1 }
     }' "$6/time-sampler-test-profile.txt"
