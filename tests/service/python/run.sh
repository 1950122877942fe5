#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Python client test (ctest service.python_health_reflection): a store made by the CLI, one
# `topomorph serve`, then health_reflection.py with Debian's python3-grpcio. Exit 77 (skipped) with
# the reason when /usr/bin/python3 lacks grpc.
#   run.sh TOPOMORPH_BINARY WORK
set -euo pipefail
bin=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
python=/usr/bin/python3
"$python" -c 'import grpc, google.protobuf' 2>/dev/null ||
  { echo "SKIPPED: $python cannot import grpc (apt-get install python3-grpcio; deploy/install-deps.sh has it)" >&2; exit 77; }

mkdir -p "$work"
tmp=$(mktemp -d "$work/run.XXXXXX")
pid=
cleanup() {
  [ -n "$pid" ] && { kill -TERM "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; }
  rm -rf "$tmp"
}
trap cleanup EXIT
"$bin" --log-level warn generate --category table --count 2 --seed 5 --out "$tmp/collection" >/dev/null
"$bin" --log-level warn allpairs --collection "$tmp/collection" --out "$tmp/store" --method baseline --threads 1 >/dev/null
"$bin" serve "$tmp/store" --listen 127.0.0.1:0 >"$tmp/serve.out" 2>"$tmp/serve.err" &
pid=$!
port=
for _ in $(seq 1 1000); do
  port=$(sed -n 's/^listening 127\.0\.0\.1:0 port \([0-9]*\).*/\1/p' "$tmp/serve.out")
  [ -n "$port" ] && break
  sleep 0.01
done
[ -n "$port" ] || { cat "$tmp/serve.err" >&2; exit 1; }
"$python" "$here/health_reflection.py" "127.0.0.1:$port"
