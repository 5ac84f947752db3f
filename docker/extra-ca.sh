#!/bin/sh
# Build-time helper of docker/Dockerfile: the optional extra CA certificate (build argument
# EXTRA_CA_CERT, PEM text, one or more certificates) for networks that intercept TLS.
#
#   seampath-extra-ca add      trust it: /usr/local/share/ca-certificates/seampath-extra-ca.crt,
#                              merged into /etc/ssl/certs/ca-certificates.crt (the bundle apt,
#                              curl and OpenSSL read) even before ca-certificates is installed
#   seampath-extra-ca env      prints "export NODE_EXTRA_CA_CERTS=<file>" for npm/Node.js, or
#                              nothing without a certificate
#   seampath-extra-ca remove   drops it again and rebuilds the bundle (the runtime image keeps
#                              Debian's CAs only)
#
# Without EXTRA_CA_CERT every command does nothing.
set -eu

crt=/usr/local/share/ca-certificates/seampath-extra-ca.crt
bundle=/etc/ssl/certs/ca-certificates.crt

case "${1:-}" in
  add)
    [ -n "${EXTRA_CA_CERT:-}" ] || exit 0
    if ! printf '%s\n' "$EXTRA_CA_CERT" | grep -q -- '-----BEGIN CERTIFICATE-----'; then
      echo "seampath-extra-ca: EXTRA_CA_CERT holds no PEM certificate (-----BEGIN CERTIFICATE-----)" >&2
      exit 1
    fi
    mkdir -p "$(dirname "$crt")" "$(dirname "$bundle")"
    printf '%s\n' "$EXTRA_CA_CERT" > "$crt"
    if command -v update-ca-certificates >/dev/null 2>&1; then
      update-ca-certificates >/dev/null
    elif ! grep -qxF -- "$(sed -n 2p "$crt")" "$bundle" 2>/dev/null; then
      cat "$crt" >> "$bundle"
    fi
    echo "seampath-extra-ca: trusting the extra CA certificate at build time"
    ;;
  env)
    [ -n "${EXTRA_CA_CERT:-}" ] && [ -f "$crt" ] && echo "export NODE_EXTRA_CA_CERTS=$crt"
    exit 0
    ;;
  remove)
    [ -n "${EXTRA_CA_CERT:-}" ] || exit 0
    rm -f "$crt"
    if command -v update-ca-certificates >/dev/null 2>&1; then
      update-ca-certificates --fresh >/dev/null
    else
      rm -f "$bundle"
    fi
    ;;
  *)
    echo "usage: seampath-extra-ca add|env|remove" >&2
    exit 2
    ;;
esac
