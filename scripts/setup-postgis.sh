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
if [ "${#need[@]}" -gt 0 ]; then
  echo "setup-postgis: installing ${need[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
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
echo "setup-postgis: PostgreSQL $V with PostGIS and pgpointcloud is ready on 127.0.0.1:5432" >&2
