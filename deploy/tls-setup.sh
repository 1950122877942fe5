#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# An example TLS setup for `topomorph serve` (README "Query service"): a private CA, a server
# certificate it signs for the given host names / addresses, and a random bearer token.
#   deploy/tls-setup.sh OUT_DIR [HOST_OR_IP ...]      (default: localhost 127.0.0.1)
# Writes OUT_DIR/ca.crt ca.key server.crt server.key token (keys and token mode 600).
# Clients need ca.crt (--tls-ca) and the token (--token-file). For production, use your
# organisation's CA instead of this self-made one; keep ca.key offline.
set -euo pipefail
out=${1:?usage: tls-setup.sh OUT_DIR [HOST_OR_IP ...]}
shift
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(localhost 127.0.0.1)
command -v openssl >/dev/null || { echo "tls-setup: openssl is not installed" >&2; exit 69; }
mkdir -p "$out"
umask 077

san=""
for n in "${names[@]}"; do
  if [[ $n =~ ^[0-9.]+$ || $n == *:* ]]; then san+="IP:$n,"; else san+="DNS:$n,"; fi
done
san=${san%,}

openssl req -x509 -newkey rsa:3072 -nodes -days 3650 -subj "/CN=topomorph query CA" \
  -keyout "$out/ca.key" -out "$out/ca.crt" 2>/dev/null
openssl req -newkey rsa:3072 -nodes -subj "/CN=${names[0]}" -keyout "$out/server.key" -out "$out/server.csr" 2>/dev/null
printf 'subjectAltName=%s\nextendedKeyUsage=serverAuth\nbasicConstraints=CA:FALSE\n' "$san" >"$out/server.ext"
openssl x509 -req -in "$out/server.csr" -CA "$out/ca.crt" -CAkey "$out/ca.key" -CAcreateserial -days 825 \
  -extfile "$out/server.ext" -out "$out/server.crt" 2>/dev/null
rm -f "$out/server.csr" "$out/server.ext" "$out/ca.srl"
head -c 32 /dev/urandom | base64 | tr -d '\n=' >"$out/token"
chmod 600 "$out/ca.key" "$out/server.key" "$out/token"
chmod 644 "$out/ca.crt" "$out/server.crt"
echo "tls-setup: wrote $out/{ca.crt,ca.key,server.crt,server.key,token} for ${names[*]}" >&2
echo "  serve: topomorph serve RESULTS --listen 0.0.0.0:50051 --tls-cert $out/server.crt --tls-key $out/server.key --token-file $out/token" >&2
echo "  query: topomorph query ${names[0]}:50051 --tls-ca $out/ca.crt --token-file $out/token status" >&2
