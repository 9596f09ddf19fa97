-- SQL API for analysts: routes and accessibility questions on a dataset's graphs
-- (thesis §4.3.4 accessibility NRG, §4.4 navigation graph; contract "Tables":
-- edges are pgRouting-shaped, `wheelchair` false on stairs and narrow doors).
-- Documented with runnable examples in docs/sql.md (checked by tests/sql_api.rs).

-- pgRouting when the server has it; indoor.route falls back to plain PL/pgSQL otherwise.
DO $$
BEGIN
  IF EXISTS (SELECT 1 FROM pg_available_extensions WHERE name = 'pgrouting') THEN
    BEGIN
      CREATE EXTENSION IF NOT EXISTS pgrouting;
    EXCEPTION WHEN OTHERS THEN
      -- Not allowed (no superuser) or broken: keep going, indoor.route has a fallback.
      RAISE NOTICE 'pgrouting is available but cannot be installed (%); indoor.route uses its PL/pgSQL Dijkstra', SQLERRM;
    END;
  END IF;
END
$$;

-- A dataset's id by name, with a clear error.
CREATE OR REPLACE FUNCTION indoor._il_dataset_id(dataset text)
RETURNS integer
LANGUAGE plpgsql STABLE STRICT
AS $$
DECLARE
  id integer;
BEGIN
  SELECT d.id INTO id FROM indoor.dataset d WHERE d.name = _il_dataset_id.dataset;
  IF id IS NULL THEN
    RAISE EXCEPTION 'dataset % not found', _il_dataset_id.dataset USING HINT = 'see indoorload datasets list';
  END IF;
  RETURN id;
END
$$;

-- The edge SQL handed to pgRouting: the navigation graph of one dataset, with the
-- wheelchair profile closing (cost -1) every edge whose wheelchair flag is false.
CREATE OR REPLACE FUNCTION indoor._il_route_edges_sql(dataset_id integer, wheelchair boolean)
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT format(
    'SELECT id, source, target, '
    'CASE WHEN %1$L::boolean AND NOT wheelchair THEN -1 ELSE cost END AS cost, '
    'CASE WHEN %1$L::boolean AND NOT wheelchair THEN -1 ELSE reverse_cost END AS reverse_cost '
    'FROM indoor.edge WHERE dataset_id = %2$s AND graph = ''navigation''',
    wheelchair, dataset_id)
$$;

-- Dijkstra by pgRouting (pgr_dijkstra, directed: cost one way, reverse_cost the other).
CREATE OR REPLACE FUNCTION indoor._il_route_pgr(dataset_id integer, from_node integer, to_node integer, wheelchair boolean)
RETURNS TABLE (seq integer, node integer, edge integer, cost double precision, agg_cost double precision, geom geometry)
LANGUAGE plpgsql STABLE
AS $$
BEGIN
  -- Dynamic: this file must install where pgRouting is missing too.
  RETURN QUERY EXECUTE format($q$
    SELECT d.seq::integer, d.node::integer, d.edge::integer, d.cost, d.agg_cost,
           CASE WHEN e.id IS NULL THEN NULL
                WHEN e.source = d.node THEN e.geom ELSE ST_Reverse(e.geom) END::geometry
    FROM pgr_dijkstra(%L, %s::bigint, %s::bigint, true) d
    LEFT JOIN indoor.edge e ON e.dataset_id = %s AND e.graph = 'navigation' AND e.id = d.edge
    ORDER BY d.seq$q$,
    indoor._il_route_edges_sql(_il_route_pgr.dataset_id, _il_route_pgr.wheelchair), from_node, to_node, _il_route_pgr.dataset_id);
END
$$;

-- Dijkstra in plain PL/pgSQL, for servers without pgRouting: same rows as pgr_dijkstra
-- (one per node of the path, the edge leaving it, its cost, the cost so far; the last
-- row has edge -1), nothing when there is no path or from = to.
-- Arcs are held in CSR form (arcs sorted by tail, first arc of each node); the next
-- node is the cheapest unsettled one (O(V²+E), fine for indoor graphs of a few
-- thousand nodes).
CREATE OR REPLACE FUNCTION indoor._il_route_plain(dataset_id integer, from_node integer, to_node integer, wheelchair boolean)
RETURNS TABLE (seq integer, node integer, edge integer, cost double precision, agg_cost double precision, geom geometry)
LANGUAGE plpgsql STABLE
AS $$
#variable_conflict use_column
DECLARE
  ids integer[];              -- node ids, position = dense index
  first_arc integer[];        -- first arc of each node (arcs sorted by tail), n + 1 entries
  arc_head integer[]; arc_cost double precision[]; arc_edge integer[];
  dist double precision[]; prev_arc integer[]; settled boolean[];
  n integer; src integer; dst integer; u integer; a integer; best double precision;
  path_nodes integer[] := '{}'; path_arcs integer[] := '{}';
  total double precision := 0;
  arc_tail integer[];
  r record;
  ds integer := _il_route_plain.dataset_id;
BEGIN
  -- Nodes of the navigation graph, densely numbered.
  SELECT array_agg(x.id ORDER BY x.id) INTO ids FROM indoor.node x WHERE x.dataset_id = ds AND x.graph = 'navigation';
  n := coalesce(array_length(ids, 1), 0);
  src := array_position(ids, from_node);
  dst := array_position(ids, to_node);
  IF src IS NULL OR dst IS NULL OR src = dst THEN
    RETURN;
  END IF;

  -- Directed arcs with the same costs pgr_dijkstra would see (negative = closed), sorted by tail.
  SELECT array_agg(t.tail ORDER BY t.tail, t.eid, t.head), array_agg(t.head ORDER BY t.tail, t.eid, t.head),
         array_agg(t.c ORDER BY t.tail, t.eid, t.head), array_agg(t.eid ORDER BY t.tail, t.eid, t.head)
    INTO arc_tail, arc_head, arc_cost, arc_edge
  FROM (
    SELECT ns.ord::integer AS tail, nt.ord::integer AS head, e.c, e.eid
    FROM (SELECT x.id AS eid, x.source AS s, x.target AS t,
                 CASE WHEN _il_route_plain.wheelchair AND NOT x.wheelchair THEN -1 ELSE x.cost END AS c
          FROM indoor.edge x WHERE x.dataset_id = ds AND x.graph = 'navigation'
          UNION ALL
          SELECT x.id, x.target, x.source,
                 CASE WHEN _il_route_plain.wheelchair AND NOT x.wheelchair THEN -1 ELSE x.reverse_cost END
          FROM indoor.edge x WHERE x.dataset_id = ds AND x.graph = 'navigation') e
    JOIN unnest(ids) WITH ORDINALITY ns(id, ord) ON ns.id = e.s
    JOIN unnest(ids) WITH ORDINALITY nt(id, ord) ON nt.id = e.t
    WHERE e.c >= 0) t;

  -- CSR offsets: first_arc[v] .. first_arc[v + 1] - 1 are v's arcs.
  first_arc := array_fill(NULL::integer, ARRAY[n + 1]);
  a := coalesce(array_length(arc_tail, 1), 0);
  first_arc[n + 1] := a + 1;
  FOR v IN REVERSE n..1 LOOP
    first_arc[v] := first_arc[v + 1];
    WHILE first_arc[v] > 1 AND arc_tail[first_arc[v] - 1] = v LOOP
      first_arc[v] := first_arc[v] - 1;
    END LOOP;
  END LOOP;

  -- Dijkstra.
  dist := array_fill('Infinity'::double precision, ARRAY[n]);
  prev_arc := array_fill(NULL::integer, ARRAY[n]);
  settled := array_fill(false, ARRAY[n]);
  dist[src] := 0;
  LOOP
    -- The cheapest unsettled node.
    u := NULL; best := 'Infinity';
    FOR v IN 1..n LOOP
      IF NOT settled[v] AND dist[v] < best THEN
        u := v; best := dist[v];
      END IF;
    END LOOP;
    EXIT WHEN u IS NULL OR u = dst;
    settled[u] := true;
    -- Relax its arcs.
    FOR k IN first_arc[u]..first_arc[u + 1] - 1 LOOP
      IF dist[u] + arc_cost[k] < dist[arc_head[k]] THEN
        dist[arc_head[k]] := dist[u] + arc_cost[k];
        prev_arc[arc_head[k]] := k;
      END IF;
    END LOOP;
  END LOOP;
  IF u IS NULL THEN
    RETURN;  -- unreachable
  END IF;

  -- Walk back from the target.
  u := dst;
  WHILE u <> src LOOP
    a := prev_arc[u];
    path_arcs := a || path_arcs;
    u := arc_tail[a];
  END LOOP;

  -- One row per node of the path, as pgr_dijkstra gives them.
  FOR k IN 1..array_length(path_arcs, 1) LOOP
    a := path_arcs[k];
    seq := k; node := ids[arc_tail[a]]; edge := arc_edge[a]; cost := arc_cost[a]; agg_cost := total;
    SELECT CASE WHEN x.source = ids[arc_tail[a]] THEN x.geom ELSE ST_Reverse(x.geom) END INTO geom
      FROM indoor.edge x WHERE x.dataset_id = ds AND x.graph = 'navigation' AND x.id = arc_edge[a];
    total := total + arc_cost[a];
    RETURN NEXT;
  END LOOP;
  seq := array_length(path_arcs, 1) + 1; node := ids[dst]; edge := -1; cost := 0; agg_cost := total; geom := NULL;
  RETURN NEXT;
END
$$;

-- The public route function.
CREATE OR REPLACE FUNCTION indoor.route(dataset text, from_node integer, to_node integer, wheelchair boolean DEFAULT false)
RETURNS TABLE (seq integer, node integer, edge integer, cost double precision, agg_cost double precision, geom geometry)
LANGUAGE plpgsql STABLE
AS $$
#variable_conflict use_column
DECLARE
  ds integer := indoor._il_dataset_id(dataset);
BEGIN
  -- pgRouting when installed in this database, else the PL/pgSQL fallback.
  IF EXISTS (SELECT 1 FROM pg_proc WHERE proname = 'pgr_dijkstra') THEN
    RETURN QUERY SELECT * FROM indoor._il_route_pgr(ds, from_node, to_node, route.wheelchair);
  ELSE
    RETURN QUERY SELECT * FROM indoor._il_route_plain(ds, from_node, to_node, route.wheelchair);
  END IF;
END
$$;
COMMENT ON FUNCTION indoor.route(text, integer, integer, boolean) IS
  'route(dataset, from_node, to_node, wheelchair = false) -> (seq, node, edge, cost, agg_cost, geom): shortest walk on the navigation graph (thesis §4.4) between two node ids, pgr_dijkstra-shaped (last row edge = -1; geom = the edge in walking direction). wheelchair = true closes edges with wheelchair = false (stairs, narrow doors; thesis §4.3.4, contract "Tables"). Uses pgRouting pgr_dijkstra when installed, else a PL/pgSQL Dijkstra. Docs: docs/sql.md.';

-- Doors narrower than w metres (thesis §4.3.4: door width decides accessibility), with their storey.
-- PL/pgSQL: the storey column comes with a later migration (migrations/V12__storeys.sql).
DROP FUNCTION IF EXISTS indoor.doors_narrower_than(text, double precision);
CREATE FUNCTION indoor.doors_narrower_than(dataset text, w double precision)
RETURNS TABLE (id integer, width_m double precision, height_m double precision, space_a integer, space_b integer, storey integer, geom geometry)
LANGUAGE plpgsql STABLE STRICT
AS $$
BEGIN
  RETURN QUERY
  SELECT d.id, d.width_m, d.height_m, d.space_a, d.space_b, d.storey, d.geom
  FROM indoor.door d
  WHERE d.dataset_id = indoor._il_dataset_id(doors_narrower_than.dataset) AND d.width_m < doors_narrower_than.w
  ORDER BY d.width_m, d.id;
END
$$;
COMMENT ON FUNCTION indoor.doors_narrower_than(text, double precision) IS
  'doors_narrower_than(dataset, w) -> (id, width_m, height_m, space_a, space_b, storey, geom): doors whose clear width (thesis §4.3.4) is below w metres, narrowest first, with their indoor.storey id. Docs: docs/sql.md.';

-- Nodes of the navigation graph reachable from a node without climbing a stair.
-- An edge climbs a stair when both its ends are stair nodes or lie in stair spaces, so
-- the foot of a stair is reachable but the stair itself is not. Ramps (slope spaces)
-- and narrow doors are allowed. Edge directions are respected (cost / reverse_cost < 0 = closed).
CREATE OR REPLACE FUNCTION indoor.reachable_without_stairs(dataset text, from_node integer)
RETURNS TABLE (node integer, kind text, space_id integer, geom geometry)
LANGUAGE sql STABLE STRICT
AS $$
  WITH RECURSIVE
  ds AS (SELECT indoor._il_dataset_id(reachable_without_stairs.dataset) AS id),
  -- Navigation nodes, flagged when they are on a stair.
  n AS (
    SELECT x.id, x.kind, x.space_id, x.geom,
           (x.kind = 'stair' OR coalesce(s.kind = 'stair', false)) AS on_stair
    FROM indoor.node x
    JOIN ds ON x.dataset_id = ds.id
    LEFT JOIN indoor.space s ON s.dataset_id = ds.id AND s.id = x.space_id
    WHERE x.graph = 'navigation'),
  -- Directed arcs that stay off the stairs.
  arc AS (
    SELECT a.tail, a.head
    FROM (SELECT e.source AS tail, e.target AS head, e.cost AS c FROM indoor.edge e JOIN ds ON e.dataset_id = ds.id WHERE e.graph = 'navigation'
          UNION ALL
          SELECT e.target, e.source, e.reverse_cost FROM indoor.edge e JOIN ds ON e.dataset_id = ds.id WHERE e.graph = 'navigation') a
    JOIN n nt ON nt.id = a.tail
    JOIN n nh ON nh.id = a.head
    WHERE a.c >= 0 AND NOT (nt.on_stair AND nh.on_stair)),
  -- Breadth-first closure; UNION (not ALL) stops at nodes already found.
  r(id) AS (
    SELECT n.id FROM n WHERE n.id = reachable_without_stairs.from_node
    UNION
    SELECT arc.head FROM r JOIN arc ON arc.tail = r.id)
  SELECT n.id, n.kind, n.space_id, n.geom FROM r JOIN n ON n.id = r.id ORDER BY n.id
$$;
COMMENT ON FUNCTION indoor.reachable_without_stairs(text, integer) IS
  'reachable_without_stairs(dataset, from_node) -> (node, kind, space_id, geom): navigation-graph nodes (thesis §4.4) reachable from from_node without an edge between two stair nodes/stair-space nodes (§4.3.2 stairs); ramps and narrow doors count as passable. Docs: docs/sql.md.';

-- The storeys of a dataset (indoor.storey, derived by the pipeline: src/storeys) with
-- what each holds. A stair or ramp counts on every storey it joins.
-- PL/pgSQL: indoor.storey comes with a later migration (migrations/V12__storeys.sql).
DROP FUNCTION IF EXISTS indoor.storeys(text);
CREATE FUNCTION indoor.storeys(dataset text)
RETURNS TABLE (storey integer, level integer, name text, floor_z double precision, ceiling_z double precision,
               n_spaces integer, n_doors integer, n_nodes integer, n_edges integer)
LANGUAGE plpgsql STABLE STRICT
AS $$
DECLARE
  ds integer := indoor._il_dataset_id(dataset);
BEGIN
  RETURN QUERY
  SELECT st.id, st.level, st.name, st.floor_z, st.ceiling_z,
         (SELECT count(*) FROM indoor.space x WHERE x.dataset_id = ds AND st.id BETWEEN x.storey AND x.storey_to)::integer,
         (SELECT count(*) FROM indoor.door x WHERE x.dataset_id = ds AND x.storey = st.id)::integer,
         (SELECT count(*) FROM indoor.node x WHERE x.dataset_id = ds AND x.storey = st.id)::integer,
         (SELECT count(*) FROM indoor.edge x WHERE x.dataset_id = ds AND st.id BETWEEN x.storey AND x.storey_to)::integer
  FROM indoor.storey st WHERE st.dataset_id = ds ORDER BY st.id;
END
$$;
COMMENT ON FUNCTION indoor.storeys(text) IS
  'storeys(dataset) -> (storey, level, name, floor_z, ceiling_z, n_spaces, n_doors, n_nodes, n_edges): the storeys of indoor.storey (issue 15) with the spaces, doors, nodes and edges of both graphs on each (stairs and ramps count on every storey they join). Docs: docs/sql.md.';

-- Floor area per storey: the rooms, corridors and halls of each storey of indoor.storey.
-- (Before issue 15 this took a storey_gap of its own, 1.5 m; the one rule is now the
-- pipeline's, parameters storeys.gap and storeys.min_height.)
DROP FUNCTION IF EXISTS indoor.floor_area_per_storey(text, double precision);
DROP FUNCTION IF EXISTS indoor.floor_area_per_storey(text);
CREATE FUNCTION indoor.floor_area_per_storey(dataset text)
RETURNS TABLE (storey integer, name text, floor_z double precision, n_spaces integer, area_m2 double precision)
LANGUAGE plpgsql STABLE STRICT
AS $$
DECLARE
  ds integer := indoor._il_dataset_id(dataset);
BEGIN
  RETURN QUERY
  -- Stairs and slopes join storeys and belong to none; area_m2 is the space's own, else its polygon's.
  SELECT st.id, st.name, st.floor_z, count(x.id)::integer, sum(coalesce(x.area_m2, ST_Area(x.geom)))
  FROM indoor.storey st
  JOIN indoor.space x ON x.dataset_id = ds AND x.storey = st.id AND x.kind NOT IN ('stair', 'slope')
  WHERE st.dataset_id = ds
  GROUP BY st.id, st.name, st.floor_z
  ORDER BY st.id;
END
$$;
COMMENT ON FUNCTION indoor.floor_area_per_storey(text) IS
  'floor_area_per_storey(dataset) -> (storey, name, floor_z, n_spaces, area_m2): rooms/corridors/halls (thesis §4.3.3 polygons; area_m2, else the polygon area) of each storey of indoor.storey (issue 15). Stairs and slopes are left out. Docs: docs/sql.md.';
