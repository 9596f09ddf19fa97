//! PostGIS access: migrations, binary COPY, EWKB, one reader/writer per table.
