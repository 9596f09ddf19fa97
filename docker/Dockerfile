# PostGIS 3.3 + pgRouting 3.4 on PostgreSQL 15 (Debian 12), plus pgpointcloud
# (indoorload stores the raw points as its patches). Built by docker-compose.yml.
FROM pgrouting/pgrouting:15-3.3-3.4
RUN apt-get update \
 && apt-get install -y --no-install-recommends postgresql-15-pointcloud \
 && rm -rf /var/lib/apt/lists/* \
 && test -f /usr/share/postgresql/15/extension/pointcloud_postgis.control
