#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Node.js client test (ctest service.node_client): installs the pinned npm packages with
# `npm ci` into WORK, makes a small store with the topomorph CLI (and a copy with a blend run),
# starts two servers (plaintext on the copy; TLS + token on the store, with a certificate made here
# by openssl), runs client_test.js, stops the servers.
# Exit 77 (skipped) with the reason when node, npm, openssl or the npm registry is unavailable.
#   run.sh TOPOMORPH_BINARY WORK
set -euo pipefail
bin=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../../.." && pwd)

skip() { echo "SKIPPED: $*" >&2; exit 77; }
command -v node >/dev/null || skip "node is not installed (deploy/install-deps.sh installs nodejs and npm)"
command -v npm >/dev/null || skip "npm is not installed (deploy/install-deps.sh installs nodejs and npm)"
command -v openssl >/dev/null || skip "openssl is not installed"

mkdir -p "$work"
# npm ci only when the lockfile changed since the last install in WORK.
if ! cmp -s "$here/package-lock.json" "$work/package-lock.json" || [ ! -d "$work/node_modules/@grpc/grpc-js" ]; then
  rm -rf "$work/node_modules"
  cp "$here/package.json" "$here/package-lock.json" "$work/"
  (cd "$work" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error) ||
    skip "npm ci could not install the pinned packages (is the npm registry reachable?)"
fi
cp "$here/client_test.js" "$work/"

tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT

"$bin" --log-level warn generate --category chair --count 3 --seed 7 --out "$tmp/collection" >/dev/null
"$bin" --log-level warn allpairs --collection "$tmp/collection" --out "$tmp/store" --threads 1 >/dev/null
# The plain server serves a copy with a blend run of chair_000 -> chair_001 (the TLS one has none).
cp -r "$tmp/store" "$tmp/blendstore"
chairs="$tmp/collection/chair"
"$bin" --log-level warn blend "$chairs/chair_000.xml" "$chairs/chair_001.xml" --paths 2 --inbetweens 3 \
  --out "$tmp/blendstore/blends/c01" >/dev/null
"$bin" --log-level warn blend-at "$chairs/chair_000.xml" "$chairs/chair_001.xml" --t 0.5 --out "$tmp/live.json" >/dev/null
openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost \
  -addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout "$tmp/server.key" -out "$tmp/server.crt" 2>/dev/null
head -c 24 /dev/urandom | base64 >"$tmp/token"
chmod 600 "$tmp/token" "$tmp/server.key"

# start NAME FLAGS...: a server on an ephemeral port, its port in $port. Runs in this shell (not in
# a $(...) subshell), so its pid reaches `pids` and the trap stops it.
start() {
  local name=$1
  local store=$2
  shift 2
  "$bin" serve "$store" --listen 127.0.0.1:0 "$@" >"$tmp/$name.out" 2>"$tmp/$name.err" &
  pids+=($!)
  port=
  for _ in $(seq 1 1000); do
    port=$(sed -n 's/^listening 127\.0\.0\.1:0 port \([0-9]*\).*/\1/p' "$tmp/$name.out")
    [ -n "$port" ] && return 0
    sleep 0.01
  done
  cat "$tmp/$name.err" >&2
  return 1
}
start plain "$tmp/blendstore"
plain_port=$port
start tls "$tmp/store" --tls-cert "$tmp/server.crt" --tls-key "$tmp/server.key" --token-file "$tmp/token"
tls_port=$port

info=$("$bin" --json store info "$tmp/store")
nearest=$("$bin" --json store nearest "$tmp/store" -k 2 --distance energy)
covered=$("$bin" --json store nearest "$tmp/store" -k 2)
node -e '
  const [info, nearest, covered, live, dir] = process.argv.slice(1);
  const n = JSON.parse(nearest);
  process.stdout.write(JSON.stringify({info: JSON.parse(info), nearest: n, nearest_covered: JSON.parse(covered),
    names: n.map((r) => r.shape), k: 2, live_graph: JSON.parse(live), store_dir: dir}));
' "$info" "$nearest" "$covered" "$(cat "$tmp/live.json")" "$tmp/store" >"$tmp/expected.json"

cd "$work"
node client_test.js "$repo/proto" "127.0.0.1:$plain_port" "localhost:$tls_port" "$tmp/server.crt" "$tmp/token" "$tmp/expected.json"
