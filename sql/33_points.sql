-- The raw cloud for analysts and the loader (issue 13), installed by V11;
-- every statement is re-runnable (CREATE OR REPLACE).
--
-- `indoor.point` keeps the contract's columns (dataset_id, id, geom PointZ,
-- gps_time, intensity, classification) as a view over the patches of
-- `indoor.point_patch` (sql/10_point_patches.sql): what read the table reads
-- the view. Filter by dataset_id (it is pushed down to the partitions); for
-- a place, filter the patches first with the envelope index:
--
--   SELECT p.* FROM indoor.points_near('demo', ST_MakeEnvelope(2, 3, 3, 4), 0.0) p;

-- The pcid of a point format (srid + schema document), registered on first
-- use; identical formats are shared. Serialised so concurrent loads do not
-- pick the same new pcid.
CREATE OR REPLACE FUNCTION indoor.point_format(p_srid integer, p_schema text)
RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    r integer;
BEGIN
    PERFORM pg_advisory_xact_lock(7424, -13);
    SELECT pcid INTO r FROM pointcloud_formats WHERE srid = p_srid AND schema = p_schema;
    IF r IS NOT NULL THEN
        RETURN r;
    END IF;
    SELECT coalesce(max(pcid), 0) + 1 INTO r FROM pointcloud_formats;
    IF r >= 65536 THEN
        RAISE EXCEPTION 'pointcloud_formats is full (pcid must be < 65536)';
    END IF;
    INSERT INTO pointcloud_formats (pcid, srid, schema) VALUES (r, p_srid, p_schema);
    RETURN r;
END
$$;
COMMENT ON FUNCTION indoor.point_format(integer, text) IS
  'pcid of the pgpointcloud format (p_srid: CRS; p_schema: PointCloudSchema XML), registered on first use.';

-- One row per point: the patches exploded (PC_Explode), coordinates as PostGIS points.
CREATE OR REPLACE VIEW indoor.point AS
SELECT pp.dataset_id,
       pp.first_point + e.n - 1 AS id,
       ST_SetSRID(ST_MakePoint(v.a[1], v.a[2], v.a[3]), ds.srid)::geometry(PointZ) AS geom,
       NULLIF(v.a[4], 'NaN'::float8) AS gps_time,
       v.a[5]::integer AS intensity,
       v.a[6]::smallint AS classification
FROM indoor.point_patch pp
JOIN indoor.dataset ds ON ds.id = pp.dataset_id
CROSS JOIN LATERAL PC_Explode(pp.pa) WITH ORDINALITY AS e(pt, n)
CROSS JOIN LATERAL (SELECT PC_Get(e.pt) AS a) v;
COMMENT ON VIEW indoor.point IS
  'Input points, one row per point (contract columns), exploded from indoor.point_patch. Filter by dataset_id; for a place use indoor.points_near.';

-- The points of dataset p_dataset within p_distance (2D, metres) of p_geom:
-- the envelope index picks the patches, then each point is tested.
CREATE OR REPLACE FUNCTION indoor.points_near(p_dataset text, p_geom geometry, p_distance double precision DEFAULT 0.0)
RETURNS TABLE (id bigint, geom geometry(PointZ), gps_time double precision, intensity integer, classification smallint)
LANGUAGE sql STABLE AS $$
    WITH d AS (SELECT ds.id, ds.srid FROM indoor.dataset ds WHERE ds.name = p_dataset),
    g AS (SELECT ST_SetSRID(p_geom, d.srid) AS g FROM d)
    SELECT x.id, x.geom, x.gps_time, x.intensity, x.classification
    FROM d, g, indoor.point_patch pp
    CROSS JOIN LATERAL (
        SELECT pp.first_point + e.n - 1 AS id,
               ST_SetSRID(ST_MakePoint(v.a[1], v.a[2], v.a[3]), d.srid)::geometry(PointZ) AS geom,
               NULLIF(v.a[4], 'NaN'::float8) AS gps_time, v.a[5]::integer AS intensity, v.a[6]::smallint AS classification
        FROM PC_Explode(pp.pa) WITH ORDINALITY AS e(pt, n), LATERAL (SELECT PC_Get(e.pt) AS a) v
    ) x
    WHERE pp.dataset_id = d.id
      AND PC_EnvelopeGeometry(pp.pa) && ST_Expand(g.g, p_distance)
      AND ST_DWithin(x.geom, g.g, p_distance)
$$;
COMMENT ON FUNCTION indoor.points_near(text, geometry, double precision) IS
  'Points of dataset p_dataset within p_distance metres (2D) of p_geom (given in the dataset''s CRS; its SRID is set to the dataset''s), read from the patches the envelope index finds.';
