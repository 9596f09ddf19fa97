-- Per-dataset QGIS layers (contract: ../shared/CONTRACT.md, "Tables": "GiST-indexed
-- where QGIS reads them, and every table QGIS reads has an integer primary key").
--
-- `indoor.publish_layers(dataset_id)` makes a schema `ds_<name>` holding one
-- view per layer of that dataset. Every view
--   * is filtered to the dataset (by id, so the partitions are pruned at plan time),
--   * has an integer column `id` that is unique (QGIS needs a named key for views),
--   * casts its geometry with a typmod carrying the dataset's SRID, e.g.
--     `geom::geometry(PointZ, 28992)` (FINDINGS, QGIS: without it a view shows as
--     generic GEOMETRY with SRID 0 and QGIS scans the whole table to guess).
-- Rerun it after a dataset is re-ingested or re-processed (the id changes).
--
-- Layers (thesis chapters 4 and 6: spaces §4.3.3, doors §4.2.2/§4.3.4, the
-- connectivity NRG §4.3.2, the subspaced navigation graph §4.4):
--   spaces, doors, stair_nodes, nodes, edges, connectivity_nodes, connectivity_edges,
--   navigation_nodes, navigation_edges, wall_voxels, walkable_voxels.
-- Every view carries `storey` (indoor.storey id: filter on it, e.g. "storey" = 1 in
-- QGIS) and `level` (the storey's floor number); spaces and edges also `storey_to`,
-- the storey of the top of a stair or ramp (= storey elsewhere), so a stair shows
-- on both storeys it joins with "storey" <= N AND "storey_to" >= N (issue 15).

-- The schema name of a dataset's layers: `ds_` + the name, lower-cased, anything but
-- [a-z0-9_] replaced by `_`, cut to 63 bytes (PostgreSQL's identifier limit).
CREATE OR REPLACE FUNCTION indoor._il_layer_schema(dataset_name text)
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT 'ds_' || left(regexp_replace(lower(dataset_name), '[^a-z0-9_]', '_', 'g'), 60)
$$;
COMMENT ON FUNCTION indoor._il_layer_schema(text) IS
  'Schema holding the QGIS layers of the dataset called dataset_name: ds_<sanitised name>.';

-- The layers published for every dataset, with their geometry type for QGIS
-- (layer_styles.type wants Point/Line/Polygon). One place to list them, shared by
-- publish_styles and the tests.
CREATE OR REPLACE FUNCTION indoor.layer_names()
RETURNS TABLE (layer text, geometry_type text)
LANGUAGE sql IMMUTABLE
AS $$
  VALUES ('spaces', 'Polygon'), ('doors', 'Point'), ('stair_nodes', 'Point'),
         ('nodes', 'Point'), ('edges', 'Line'),
         ('connectivity_nodes', 'Point'), ('connectivity_edges', 'Line'),
         ('navigation_nodes', 'Point'), ('navigation_edges', 'Line'),
         ('wall_voxels', 'Point'), ('walkable_voxels', 'Point')
$$;
COMMENT ON FUNCTION indoor.layer_names() IS
  'The views indoor.publish_layers makes in each dataset schema, with their QGIS geometry type.';

-- Remove a dataset's layer schema and its default styles (no error when there is none).
CREATE OR REPLACE FUNCTION indoor.drop_layers(dataset_id integer)
RETURNS void
LANGUAGE plpgsql
SET client_min_messages = warning  -- no NOTICE per dropped view
AS $$
DECLARE
  ds_name text;
  sch text;
BEGIN
  -- The dataset's name decides the schema name; a loading dataset has pending_name only.
  SELECT coalesce(d.name, d.pending_name) INTO ds_name FROM indoor.dataset d WHERE d.id = drop_layers.dataset_id;
  IF ds_name IS NULL THEN
    RETURN;
  END IF;
  sch := indoor._il_layer_schema(ds_name);
  -- The views only: the schema is owned by indoorload, so CASCADE drops nothing of the users' base data.
  EXECUTE format('DROP SCHEMA IF EXISTS %I CASCADE', sch);
  -- The default styles of those views, when the QGIS style table exists.
  IF to_regclass('public.layer_styles') IS NOT NULL THEN
    DELETE FROM public.layer_styles s WHERE s.f_table_catalog = current_database() AND s.f_table_schema = sch;
  END IF;
  -- The dataset's QGIS project (src/project), when the QGIS project table exists.
  IF to_regclass('public.qgis_projects') IS NOT NULL THEN
    DELETE FROM public.qgis_projects p WHERE p.name = ds_name;
  END IF;
END
$$;
COMMENT ON FUNCTION indoor.drop_layers(integer) IS
  'Drop the QGIS layer schema ds_<name> of a dataset, its rows in public.layer_styles and its project in public.qgis_projects. See indoor.publish_layers.';

-- Create (or recreate) the layer schema of one dataset.
CREATE OR REPLACE FUNCTION indoor.publish_layers(dataset_id integer)
RETURNS text
LANGUAGE plpgsql
SET client_min_messages = warning  -- no NOTICE per dropped view
AS $$
DECLARE
  ds record;
  sch text;
  -- Voxel key: (i - i0) + ni * ((j - j0) + nj * (k - k0)) + 1 over the dataset's grid range.
  i0 bigint; j0 bigint; k0 bigint; ni bigint; nj bigint; nk bigint;
  vkey text;
BEGIN
  -- The dataset: its name gives the schema, its SRID the typmod of every geometry.
  SELECT d.id, d.name, d.srid INTO ds FROM indoor.dataset d WHERE d.id = publish_layers.dataset_id;
  IF NOT FOUND THEN
    RAISE EXCEPTION 'indoor.publish_layers: no dataset with id %', publish_layers.dataset_id
      USING HINT = 'see indoor.dataset (indoorload datasets list)';
  END IF;
  IF ds.name IS NULL THEN
    RAISE EXCEPTION 'indoor.publish_layers: dataset % is still loading', ds.id;
  END IF;
  sch := indoor._il_layer_schema(ds.name);

  -- Start from nothing: drop the old views and styles of this dataset.
  PERFORM indoor.drop_layers(ds.id);
  EXECUTE format('CREATE SCHEMA %I', sch);
  EXECUTE format('COMMENT ON SCHEMA %I IS %L', sch,
    format('QGIS layers of indoorload dataset %s (id %s, SRID %s); made by indoor.publish_layers; every view has the integer key id.', ds.name, ds.id, ds.srid));

  -- Cells (§4.3.3): the α-shape floor polygon of each space.
  EXECUTE format($v$
    CREATE VIEW %I.spaces AS
    SELECT s.id, s.kind, s.class, s.floor_z, s.height_m, s.area_m2, s.n_voxels,
           s.storey, s.storey_to, st.level, st.name AS storey_name,
           s.geom::geometry(MultiPolygonZ, %s) AS geom
    FROM indoor.space s
    LEFT JOIN indoor.storey st ON st.dataset_id = s.dataset_id AND st.id = s.storey
    WHERE s.dataset_id = %s$v$, sch, ds.srid, ds.id);

  -- Doorways walked through (§4.2.2) with their clear width and height (§4.3.4).
  EXECUTE format($v$
    CREATE VIEW %I.doors AS
    SELECT d.id, d.width_m, d.height_m, d.method, d.space_a, d.space_b, d.n_crossings,
           d.storey, st.level, d.geom::geometry(PointZ, %s) AS geom
    FROM indoor.door d
    LEFT JOIN indoor.storey st ON st.dataset_id = d.dataset_id AND st.id = d.storey
    WHERE d.dataset_id = %s$v$, sch, ds.srid, ds.id);

  -- Stair top and bottom nodes of both graphs (§4.3.2: stairs are their own nodes).
  EXECUTE format($v$
    CREATE VIEW %I.stair_nodes AS
    SELECT n.id, n.graph, n.space_id, n.storey, st.level, n.geom::geometry(PointZ, %s) AS geom
    FROM indoor.node n
    LEFT JOIN indoor.storey st ON st.dataset_id = n.dataset_id AND st.id = n.storey
    WHERE n.dataset_id = %s AND n.kind = 'stair'$v$, sch, ds.srid, ds.id);

  -- Every node of both graphs; node ids are unique within a dataset.
  EXECUTE format($v$
    CREATE VIEW %I.nodes AS
    SELECT n.id, n.graph, n.kind, n.space_id, n.door_id, n.storey, st.level, n.geom::geometry(PointZ, %s) AS geom
    FROM indoor.node n
    LEFT JOIN indoor.storey st ON st.dataset_id = n.dataset_id AND st.id = n.storey
    WHERE n.dataset_id = %s$v$, sch, ds.srid, ds.id);

  -- Every edge of both graphs, pgRouting-shaped; edge ids are unique within a dataset.
  EXECUTE format($v$
    CREATE VIEW %I.edges AS
    SELECT e.id, e.graph, e.source, e.target, e.cost, e.reverse_cost, e.wheelchair,
           e.storey, e.storey_to, st.level, e.geom::geometry(LineStringZ, %s) AS geom
    FROM indoor.edge e
    LEFT JOIN indoor.storey st ON st.dataset_id = e.dataset_id AND st.id = e.storey
    WHERE e.dataset_id = %s$v$, sch, ds.srid, ds.id);

  -- One node and one edge layer per graph: the connectivity NRG (§4.3.2) and the
  -- subspaced navigation graph (§4.4).
  EXECUTE format($v$
    CREATE VIEW %1$I.connectivity_nodes AS SELECT * FROM %1$I.nodes WHERE graph = 'connectivity';
    CREATE VIEW %1$I.connectivity_edges AS SELECT * FROM %1$I.edges WHERE graph = 'connectivity';
    CREATE VIEW %1$I.navigation_nodes AS SELECT * FROM %1$I.nodes WHERE graph = 'navigation';
    CREATE VIEW %1$I.navigation_edges AS SELECT * FROM %1$I.edges WHERE graph = 'navigation'$v$, sch);

  -- The voxel grid range of the dataset, over both voxel tables, for a dense integer key.
  SELECT min(i), min(j), min(k), max(i) - min(i) + 1, max(j) - min(j) + 1, max(k) - min(k) + 1
    INTO i0, j0, k0, ni, nj, nk
  FROM (SELECT v.i, v.j, v.k FROM indoor.voxel v WHERE v.dataset_id = ds.id
        UNION ALL
        SELECT w.i, w.j, w.k FROM indoor.wall_voxel w WHERE w.dataset_id = ds.id) g;
  i0 := coalesce(i0, 0); j0 := coalesce(j0, 0); k0 := coalesce(k0, 0);
  ni := coalesce(ni, 1); nj := coalesce(nj, 1); nk := coalesce(nk, 1);
  -- The same voxel has the same key in both voxel layers; integer when it fits, else bigint.
  vkey := format('((i - %s)::bigint + %s * ((j - %s)::bigint + %s * (k - %s)::bigint) + 1)', i0, ni, j0, nj, k0);
  IF ni * nj * nk < 2147483647 THEN
    vkey := vkey || '::integer';
  END IF;

  -- Wall-sheet voxels (§4.2.2 input): where the MAT found walls scanned from both sides.
  EXECUTE format($v$
    CREATE VIEW %I.wall_voxels AS
    SELECT %s AS id, w.i, w.j, w.k, w.sheet_id, st.id AS storey, st.level, w.geom::geometry(PointZ, %s) AS geom
    FROM indoor.wall_voxel w
    LEFT JOIN indoor.storey st ON st.dataset_id = w.dataset_id AND ST_Z(w.geom) >= st.z_min AND ST_Z(w.geom) < st.z_max
    WHERE w.dataset_id = %s$v$, sch, vkey, ds.srid, ds.id);

  -- Walkable voxels (§2.2.2) with the space they were clustered into (§4.3.1).
  EXECUTE format($v$
    CREATE VIEW %I.walkable_voxels AS
    SELECT %s AS id, v.i, v.j, v.k, v.surface, v.in_door, v.cluster_id, v.space_id,
           st.id AS storey, st.level, v.geom::geometry(PointZ, %s) AS geom
    FROM indoor.voxel v
    LEFT JOIN indoor.storey st ON st.dataset_id = v.dataset_id AND ST_Z(v.geom) >= st.z_min AND ST_Z(v.geom) < st.z_max
    WHERE v.dataset_id = %s AND v.walkable$v$, sch, vkey, ds.srid, ds.id);

  -- Say on each view which column QGIS should use as its key.
  EXECUTE format($v$
    COMMENT ON VIEW %1$I.spaces IS 'Spaces (cells) of the dataset; key id; thesis §4.3.3.';
    COMMENT ON VIEW %1$I.doors IS 'Doorways at floor level with clear width/height; key id; thesis §4.2.2, §4.3.4.';
    COMMENT ON VIEW %1$I.stair_nodes IS 'Stair top/bottom nodes of both graphs; key id; thesis §4.3.2.';
    COMMENT ON VIEW %1$I.nodes IS 'Nodes of both graphs; key id.';
    COMMENT ON VIEW %1$I.edges IS 'Edges of both graphs (pgRouting-shaped); key id.';
    COMMENT ON VIEW %1$I.connectivity_nodes IS 'Connectivity NRG nodes; key id; thesis §4.3.2.';
    COMMENT ON VIEW %1$I.connectivity_edges IS 'Connectivity NRG edges; key id; thesis §4.3.2.';
    COMMENT ON VIEW %1$I.navigation_nodes IS 'Navigation graph nodes; key id; thesis §4.4.';
    COMMENT ON VIEW %1$I.navigation_edges IS 'Navigation graph edges; key id; thesis §4.4.';
    COMMENT ON VIEW %1$I.wall_voxels IS 'Wall-sheet voxels; key id (dense over the voxel grid, shared with walkable_voxels); thesis §4.2.2.';
    COMMENT ON VIEW %1$I.walkable_voxels IS 'Walkable voxels with their space; key id (dense over the voxel grid); thesis §2.2.2, §4.3.1.'$v$, sch);
  RETURN sch;
END
$$;
COMMENT ON FUNCTION indoor.publish_layers(integer) IS
  'publish_layers(dataset_id) -> schema name. Creates schema ds_<name> with typed views (geometry typmod with the dataset SRID, integer key id) of spaces, doors, stair nodes, nodes and edges of the connectivity (thesis §4.3.2) and navigation (§4.4) graphs, wall voxels and walkable voxels, for QGIS. Contract: ../shared/CONTRACT.md "Tables". Rerun after re-processing; indoor.drop_layers removes it.';
