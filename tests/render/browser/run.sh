#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The browser test of `topomorph report` (ctest render.browser_report): installs the pinned npm
# packages (playwright-core, no browser download) with `npm ci` into WORK, makes a small store with
# the topomorph CLI (two categories, all pairs, the analyses, one blend run in RESULTS/blends/),
# writes its report and loads it in Debian's headless chromium (report_test.js).
# Exit 77 (skipped) with the reason when chromium, node or npm is absent or the npm registry is
# unreachable.
#   run.sh TOPOMORPH_BINARY WORK
set -euo pipefail
bin=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)

skip() { echo "SKIPPED: $*" >&2; exit 77; }
[ -x /usr/bin/chromium ] || skip "/usr/bin/chromium is not installed (deploy/install-deps.sh installs Debian's chromium)"
command -v node >/dev/null || skip "node is not installed (deploy/install-deps.sh installs nodejs and npm)"
command -v npm >/dev/null || skip "npm is not installed (deploy/install-deps.sh installs nodejs and npm)"

mkdir -p "$work"
# npm ci only when the lockfile changed since the last install in WORK.
if ! cmp -s "$here/package-lock.json" "$work/package-lock.json" || [ ! -d "$work/node_modules/playwright-core" ]; then
  rm -rf "$work/node_modules"
  cp "$here/package.json" "$here/package-lock.json" "$work/"
  (cd "$work" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error) ||
    skip "npm ci could not install the pinned packages (is the npm registry reachable?)"
fi
cp "$here/report_test.js" "$work/"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for category in chair table; do
  "$bin" --log-level warn generate --category "$category" --count 3 --seed 7 --out "$tmp/collection/$category" >/dev/null
done
"$bin" --log-level warn allpairs --collection "$tmp/collection" --out "$tmp/store" --method baseline --threads 1 >/dev/null
"$bin" --log-level warn analyze "$tmp/store" >/dev/null
chairs=("$tmp"/collection/chair/chair/*.xml)
"$bin" --log-level warn blend "${chairs[0]}" "${chairs[1]}" --paths 2 --inbetweens 4 --seed 3 --threads 1 \
  --out "$tmp/store/blends/chairs" >/dev/null
"$bin" report "$tmp/store" --out "$tmp/report" --threads 2 --quiet

cd "$work"
# heatmap + map + per gallery row (6) a query and 4 neighbours + correspondences + blend strips.
node report_test.js "$tmp/report" 30 "$work/report-screenshot.png"
