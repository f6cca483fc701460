#!/usr/bin/env bash
# The repository carries its own specification: docs/model.md.
#  1. No file cites BENCHMARK.md (the lead's transcription, not in the repository) except
#     docs/model.md's own acknowledgement of its source.
#  2. Every citation "docs/model.md §N" (code, docs, studies, `rths controllers` output) names a
#     section that docs/model.md has ("## §N ...").
#  3. README stays a user's page: at most about 250 lines, no commit hashes.
# Usage: docs_test.sh SOURCE_DIR RTHS_EXECUTABLE
set -euo pipefail
src=$1
rths=$2
fail=0
cd "$src"
files=$(find . -path ./build -prune -o -path './build-*' -prune -o -path ./.git -prune -o -type f \
          \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.md' -o -name '*.toml' -o -name '*.py' \
             -o -name '*.sh' -o -name '*.txt' -o -name '*.cmake' -o -name '*.m' \) -print | sort)

stale=$(grep -nE 'BENCHMARK(\.md| §)' $files | grep -vE '^./(docs/model.md|tests/docs_test.sh):' || true)
if [ -n "$stale" ]; then
  echo "FAIL: references to BENCHMARK.md outside docs/model.md (cite docs/model.md §N instead):"
  echo "$stale"
  fail=1
fi
if ! grep -q 'BENCHMARK.md' docs/model.md; then
  echo "FAIL: docs/model.md no longer acknowledges its source"
  fail=1
fi

sections=$(grep -oE '^## §[0-9]+' docs/model.md | grep -oE '[0-9]+' | sort -n | tr '\n' ' ')
if [ -z "$sections" ]; then
  echo "FAIL: docs/model.md has no '## §N' sections"
  fail=1
fi
cited=$( { grep -ohE 'model\.md §[0-9]+' $files || true; "$rths" controllers --format markdown | { grep -ohE 'model\.md §[0-9]+' || true; }; } \
         | grep -oE '[0-9]+$' | sort -un)
ncited=0
for n in $cited; do
  ncited=$((ncited + 1))
  if ! grep -qE "^## §$n " docs/model.md; then
    echo "FAIL: docs/model.md §$n is cited but docs/model.md has no such section (it has: $sections)"
    grep -nE "model\.md §$n([^0-9]|$)" $files | head -5
    fail=1
  fi
done
if [ "$ncited" -lt 5 ]; then
  echo "FAIL: only $ncited sections of docs/model.md are cited: the citations were not found"
  fail=1
fi
# (The listing first, then the match: piped into `grep -q`, which stops reading at its match,
# rths's next write got SIGPIPE, and under pipefail the check failed now and then.)
listing=$("$rths" controllers --format markdown)
if [[ "$listing" != *'docs/model.md §5'* ]]; then
  echo "FAIL: 'rths controllers' does not point PI-P to docs/model.md §5"
  fail=1
fi

lines=$(wc -l < README.md)
if [ "$lines" -gt 260 ]; then
  echo "FAIL: README.md has $lines lines (a user's page: at most about 250; history goes to CHANGELOG.md and docs/performance.md)"
  fail=1
fi
hashes=$(grep -nwE '[0-9a-f]{7,40}' README.md | grep -E '[a-f]' | grep -E '[0-9]' || true)
if [ -n "$hashes" ]; then
  echo "FAIL: README.md names what look like commit hashes:"
  echo "$hashes"
  fail=1
fi
for f in CHANGELOG.md docs/performance.md docs/model.md; do
  [ -s "$f" ] || { echo "FAIL: $f is missing"; fail=1; }
done

if [ "$fail" -ne 0 ]; then exit 1; fi
echo "docs: $ncited sections of docs/model.md cited, all present; README $lines lines"
