# PostGIS for users without a local PostgreSQL: `docker compose up -d`, then
# DATABASE_URL=postgres://postgres:indoorload@127.0.0.1:5432/indoorload
# The image matches Debian 12's PostgreSQL 15 / PostGIS 3.3 / pgRouting 3.4,
# with pgpointcloud added (docker/Dockerfile): `docker compose up -d --wait --build`.
services:
  postgis:
    build:
      context: docker
    image: indoorload/postgis-pointcloud:15-3.3-3.4
    environment:
      POSTGRES_USER: postgres
      POSTGRES_PASSWORD: indoorload
      POSTGRES_DB: indoorload
    ports:
      - "127.0.0.1:5432:5432"
    volumes:
      - indoorload-pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U postgres -d indoorload"]
      interval: 5s
      timeout: 5s
      retries: 20
    restart: unless-stopped
volumes:
  indoorload-pgdata:
