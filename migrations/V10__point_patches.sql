-- V10: the raw cloud as pgpointcloud patches (issue 13).
--
-- `indoor.point` was one row per point (127 bytes a point, FINDINGS); it
-- becomes `indoor.point_patch`, one row per patch of up to a few thousand
-- spatially coherent points (`pcpatch`, dimensional compression, written by
-- indoorload itself: src/db/pcpatch.rs), LIST-partitioned by dataset like
-- the other big tables. The name `indoor.point` stays as a view that explodes
-- the patches into the contract's columns (sql/33_points.sql, V11).
--
-- Existing per-point datasets are converted here (fix forward): each gets a
-- format at 0.1 mm from its grid origin and patches of 1000 consecutive
-- points (the file order the ids kept), so `indoor.point` returns the same
-- ids, times, intensities and classes, and coordinates within 0.05 mm.

CREATE EXTENSION IF NOT EXISTS pointcloud;
CREATE EXTENSION IF NOT EXISTS pointcloud_postgis;

-- One row per patch. `first_point` numbers the points: the view's id of the
-- patch's n-th point (1-based) is first_point + n - 1.
CREATE TABLE indoor.point_patch (
    dataset_id  integer NOT NULL,
    id          integer NOT NULL,
    first_point bigint NOT NULL,
    n_points    integer NOT NULL,
    pa          pcpatch NOT NULL,
    PRIMARY KEY (dataset_id, id)
) PARTITION BY LIST (dataset_id);
COMMENT ON TABLE indoor.point_patch IS
  'Input points of each dataset as pgpointcloud patches (X, Y, Z at the file''s scale/offset, GpsTime, Intensity, Classification); one row per spatially coherent patch. indoor.point explodes them.';
COMMENT ON COLUMN indoor.point_patch.first_point IS 'id (in indoor.point) of the first point of the patch; the others follow in patch order.';

-- The pgpointcloud-PostGIS envelope index: PC_Intersects(pa, geom) and
-- PC_EnvelopeGeometry(pa) && geom read only the patches near a place.
CREATE INDEX point_patch_envelope ON indoor.point_patch USING gist (PC_EnvelopeGeometry(pa));

DO $convert$
DECLARE
    d record;
    pcid integer;
    xml text;
    part text;
BEGIN
    -- Unattached point partitions belong to loads that died midway: nothing to keep.
    FOR part IN
        SELECT c.relname FROM pg_class c JOIN pg_namespace n ON n.oid = c.relnamespace
        WHERE n.nspname = 'indoor' AND c.relname ~ '^point_p[0-9]+$' AND c.relkind = 'r'
          AND NOT EXISTS (SELECT 1 FROM pg_inherits i WHERE i.inhrelid = c.oid)
    LOOP
        EXECUTE format('DROP TABLE indoor.%I', part);
    END LOOP;

    FOR d IN
        SELECT ds.id, ds.srid, ds.origin_x, ds.origin_y, ds.origin_z
        FROM indoor.dataset ds
        WHERE EXISTS (
            SELECT 1 FROM pg_inherits i JOIN pg_class c ON c.oid = i.inhrelid
            WHERE i.inhparent = 'indoor.point'::regclass AND c.relname = 'point_p' || ds.id)
        ORDER BY ds.id
    LOOP
        xml := '<?xml version="1.0" encoding="UTF-8"?>' || E'\n'
            || '<pc:PointCloudSchema xmlns:pc="http://pointcloud.org/schemas/PC/1.1" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">' || E'\n'
            || format('<pc:dimension><pc:position>1</pc:position><pc:size>4</pc:size><pc:description>X coordinate</pc:description><pc:name>X</pc:name><pc:interpretation>int32_t</pc:interpretation><pc:scale>0.0001</pc:scale><pc:offset>%s</pc:offset><pc:active>true</pc:active></pc:dimension>', d.origin_x) || E'\n'
            || format('<pc:dimension><pc:position>2</pc:position><pc:size>4</pc:size><pc:description>Y coordinate</pc:description><pc:name>Y</pc:name><pc:interpretation>int32_t</pc:interpretation><pc:scale>0.0001</pc:scale><pc:offset>%s</pc:offset><pc:active>true</pc:active></pc:dimension>', d.origin_y) || E'\n'
            || format('<pc:dimension><pc:position>3</pc:position><pc:size>4</pc:size><pc:description>Z coordinate</pc:description><pc:name>Z</pc:name><pc:interpretation>int32_t</pc:interpretation><pc:scale>0.0001</pc:scale><pc:offset>%s</pc:offset><pc:active>true</pc:active></pc:dimension>', d.origin_z) || E'\n'
            || '<pc:dimension><pc:position>4</pc:position><pc:size>8</pc:size><pc:description>GPS time (NaN when the file has none)</pc:description><pc:name>GpsTime</pc:name><pc:interpretation>double</pc:interpretation><pc:active>true</pc:active></pc:dimension>' || E'\n'
            || '<pc:dimension><pc:position>5</pc:position><pc:size>2</pc:size><pc:description>Return intensity</pc:description><pc:name>Intensity</pc:name><pc:interpretation>uint16_t</pc:interpretation><pc:active>true</pc:active></pc:dimension>' || E'\n'
            || '<pc:dimension><pc:position>6</pc:position><pc:size>1</pc:size><pc:description>ASPRS classification</pc:description><pc:name>Classification</pc:name><pc:interpretation>uint8_t</pc:interpretation><pc:active>true</pc:active></pc:dimension>' || E'\n'
            || '<pc:metadata><Metadata name="compression">dimensional</Metadata></pc:metadata>' || E'\n'
            || '</pc:PointCloudSchema>' || E'\n';
        SELECT f.pcid INTO pcid FROM pointcloud_formats f WHERE f.srid = d.srid AND f.schema = xml;
        IF pcid IS NULL THEN
            SELECT coalesce(max(f.pcid), 0) + 1 INTO pcid FROM pointcloud_formats f;
            INSERT INTO pointcloud_formats (pcid, srid, schema) VALUES (pcid, d.srid, xml);
        END IF;

        part := 'point_patch_p' || d.id;
        EXECUTE format('CREATE TABLE indoor.%I (LIKE indoor.point_patch INCLUDING DEFAULTS INCLUDING CONSTRAINTS)', part);
        -- 1000 consecutive points (by id) a patch; ids renumbered densely in that order.
        EXECUTE format(
            $q$INSERT INTO indoor.%I (dataset_id, id, first_point, n_points, pa)
               SELECT %s, g, min(rn) - 1, count(*),
                      PC_Patch(PC_MakePoint(%s, ARRAY[ST_X(geom), ST_Y(geom), ST_Z(geom),
                                                      coalesce(gps_time, 'NaN'::float8),
                                                      coalesce(intensity, 0), coalesce(classification, 0)]::float8[])
                               ORDER BY rn)
               FROM (SELECT p.*, row_number() OVER (ORDER BY p.id) AS rn FROM indoor.%I p) s,
                    LATERAL (SELECT ((s.rn - 1) / 1000)::integer AS g) k
               GROUP BY g$q$,
            part, d.id, pcid, 'point_p' || d.id);
        EXECUTE format('ALTER TABLE indoor.%I ADD PRIMARY KEY (dataset_id, id)', part);
        EXECUTE format('CREATE INDEX ON indoor.%I USING gist (PC_EnvelopeGeometry(pa))', part);
        EXECUTE format('ALTER TABLE indoor.%I ADD CONSTRAINT %I CHECK (dataset_id = %s)', part, part || '_ds', d.id);
        EXECUTE format('ALTER TABLE indoor.point_patch ATTACH PARTITION indoor.%I FOR VALUES IN (%s)', part, d.id);
        RAISE NOTICE 'indoorload V10: dataset % converted to point patches (pcid %)', d.id, pcid;
    END LOOP;
END
$convert$;

-- The per-point table and its partitions go; sql/33_points.sql puts a view in its place.
DROP TABLE indoor.point CASCADE;
