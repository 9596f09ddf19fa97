#!/usr/bin/env bash
# Make sure a local PostgreSQL with PostGIS, pgpointcloud (and pgRouting, xmllint, GDAL) is
# installed and running on this Debian machine. Idempotent; needs root (or sudo).
# Users without a local PostgreSQL can use docker-compose.yml instead (README).
set -euo pipefail

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi

pg_major() {
  if command -v pg_lsclusters >/dev/null 2>&1; then
    pg_lsclusters -h 2>/dev/null | awk 'NR==1{print $1}'
  elif [ -d /etc/postgresql ]; then
    ls /etc/postgresql | sort -n | tail -1
  fi
}

V="$(pg_major)"
if [ -z "$V" ]; then
  echo "setup-postgis: no PostgreSQL cluster found; installing postgresql" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq postgresql >/dev/null
  V="$(pg_major)"
fi

need=()
dpkg -s "postgresql-$V-postgis-3" >/dev/null 2>&1 || need+=("postgresql-$V-postgis-3")
dpkg -s "postgresql-$V-pgrouting" >/dev/null 2>&1 || need+=("postgresql-$V-pgrouting")
# pgpointcloud: the raw points are stored as its patches. Debian 12 ships the
# pointcloud_postgis extension in the same package; where a distribution has
# a separate postgresql-$V-pointcloud-postgis, install that too.
dpkg -s "postgresql-$V-pointcloud" >/dev/null 2>&1 || need+=("postgresql-$V-pointcloud")
if ! dpkg -s "postgresql-$V-pointcloud-postgis" >/dev/null 2>&1 \
   && apt-cache show "postgresql-$V-pointcloud-postgis" >/dev/null 2>&1; then
  need+=("postgresql-$V-pointcloud-postgis")
fi
command -v xmllint >/dev/null 2>&1 || need+=(libxml2-utils)
command -v ogr2ogr >/dev/null 2>&1 || need+=(gdal-bin)
command -v psql >/dev/null 2>&1 || need+=("postgresql-client-$V")
command -v openssl >/dev/null 2>&1 || need+=(openssl)
# The build links OpenSSL for TLS (native-tls).
dpkg -s libssl-dev >/dev/null 2>&1 || need+=(libssl-dev)
command -v pkg-config >/dev/null 2>&1 || need+=(pkg-config)
if [ "${#need[@]}" -gt 0 ]; then
  echo "setup-postgis: installing ${need[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

# TLS (tests/e2e/tls.rs): a local CA and a server certificate for 127.0.0.1 and
# localhost, made once; ssl = on through conf.d. Plain connections keep working
# (pg_hba's host lines accept both). The CA certificate is world-readable at
# $TLS_DIR/ca.crt for sslrootcert.
TLS_DIR="/etc/postgresql/$V/main/indoorload-tls"
if [ ! -s "$TLS_DIR/server.crt" ] || [ ! -s "$TLS_DIR/ca.crt" ]; then
  echo "setup-postgis: making a TLS certificate for 127.0.0.1/localhost in $TLS_DIR" >&2
  $SUDO mkdir -p "$TLS_DIR"
  tmp="$(mktemp -d)"
  openssl req -x509 -newkey rsa:2048 -nodes -days 3650 -subj "/CN=indoorload test CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign" \
    -keyout "$tmp/ca.key" -out "$tmp/ca.crt" 2>/dev/null
  openssl req -newkey rsa:2048 -nodes -subj "/CN=localhost" -keyout "$tmp/server.key" -out "$tmp/server.csr" 2>/dev/null
  printf 'subjectAltName=DNS:localhost,IP:127.0.0.1,IP:::1\nbasicConstraints=CA:FALSE\nkeyUsage=digitalSignature,keyEncipherment\nextendedKeyUsage=serverAuth\n' > "$tmp/ext"
  openssl x509 -req -in "$tmp/server.csr" -CA "$tmp/ca.crt" -CAkey "$tmp/ca.key" -CAcreateserial -days 3650 \
    -extfile "$tmp/ext" -out "$tmp/server.crt" 2>/dev/null
  $SUDO install -m 0644 "$tmp/ca.crt" "$TLS_DIR/ca.crt"
  $SUDO install -m 0644 -o postgres -g postgres "$tmp/server.crt" "$TLS_DIR/server.crt"
  $SUDO install -m 0600 -o postgres -g postgres "$tmp/server.key" "$TLS_DIR/server.key"
  rm -rf "$tmp"
fi
TLS_CONF="/etc/postgresql/$V/main/conf.d/50-indoorload-tls.conf"
want="ssl = on
ssl_cert_file = '$TLS_DIR/server.crt'
ssl_key_file = '$TLS_DIR/server.key'"
if [ "$(cat "$TLS_CONF" 2>/dev/null)" != "$want" ]; then
  $SUDO mkdir -p "$(dirname "$TLS_CONF")"
  printf '%s\n' "$want" | $SUDO tee "$TLS_CONF" >/dev/null
  if pg_isready -h 127.0.0.1 -p 5432 -q; then
    $SUDO pg_ctlcluster --skip-systemctl-redirect "$V" main reload || true
  fi
fi

# Start the cluster when it is down.
if ! pg_isready -h 127.0.0.1 -p 5432 -q; then
  echo "setup-postgis: starting PostgreSQL $V" >&2
  $SUDO pg_ctlcluster --skip-systemctl-redirect "$V" main start || true
fi
for _ in $(seq 1 60); do
  pg_isready -h 127.0.0.1 -p 5432 -q && break
  sleep 1
done
pg_isready -h 127.0.0.1 -p 5432 -q || { echo "setup-postgis: PostgreSQL did not come up on 127.0.0.1:5432" >&2; exit 1; }
if [ ! -f "/usr/share/postgresql/$V/extension/pointcloud_postgis.control" ]; then
  echo "setup-postgis: the pointcloud_postgis extension is missing after installing postgresql-$V-pointcloud" >&2
  exit 1
fi
echo "setup-postgis: PostgreSQL $V with PostGIS and pgpointcloud is ready on 127.0.0.1:5432 (TLS: sslrootcert=$TLS_DIR/ca.crt)" >&2
