-- indoorload extraction steps that are joins: door candidates (§4.2.2),
-- door-voxel marking (§4.2.2, §5.2.4), cluster merging (§4.3.1, Algorithm
-- 4.2), the doors' two spaces and the connectivity graph (§4.3.2).
--
-- Every function takes the dataset id first and works on that dataset only;
-- the Rust pipeline calls them inside its one transaction, an analyst can
-- call them by hand (`SELECT * FROM indoor.door_candidates(1)`) with other
-- parameters to see what changes. Voxel keys (i, j, k) are integer indices
-- on the dataset's grid (indoor.dataset.origin_*, voxel_size).

-- The tables of the extraction stages (indoor.space.node_geom, indoor.stair_end)
-- were created by migration V2 (migrations/V2__extraction.sql). This file holds
-- functions and views only: src/db/install.rs installs it again whenever its
-- text changes; tables change only through a new migration (migrations/README.md).

-- The centre of voxel (i, j, k) on a grid of origin (ox, oy, oz) and voxel
-- size s (§2.2.1), as the loader computes it (src/grid.rs, Grid::center).
CREATE OR REPLACE FUNCTION indoor.grid_center(
    ox double precision, oy double precision, oz double precision, s double precision, srid integer,
    i integer, j integer, k integer
) RETURNS geometry
LANGUAGE sql IMMUTABLE PARALLEL SAFE AS $$
    SELECT ST_SetSRID(ST_MakePoint(ox + (i::float8 + 0.5) * s, oy + (j::float8 + 0.5) * s, oz + (k::float8 + 0.5) * s), srid)
$$;
COMMENT ON FUNCTION indoor.grid_center(double precision, double precision, double precision, double precision, integer, integer, integer, integer) IS
  'Centre (PointZ, srid) of voxel (i, j, k) on the grid of origin (ox, oy, oz) and voxel size s.';

-- The centre of voxel (i, j, k) of dataset ds, for any voxel: indoor.voxel
-- stores it (geom) on walkable voxels only (V15).
--   SELECT v.*, indoor.voxel_center(v.dataset_id, v.i, v.j, v.k) FROM indoor.voxel v WHERE v.dataset_id = 1;
CREATE OR REPLACE FUNCTION indoor.voxel_center(ds integer, i integer, j integer, k integer) RETURNS geometry
LANGUAGE sql STABLE PARALLEL SAFE AS $$
    SELECT indoor.grid_center(d.origin_x, d.origin_y, d.origin_z, d.voxel_size, d.srid, i, j, k) FROM indoor.dataset d WHERE d.id = ds
$$;
COMMENT ON FUNCTION indoor.voxel_center(integer, integer, integer, integer) IS
  'Centre (PointZ, dataset SRID) of voxel (i, j, k) of dataset ds; indoor.voxel.geom holds it for walkable voxels only.';

-- Door candidates, both variants of §4.2.2, as one set of trajectory voxels.
--   'above':  a wall-sheet voxel lies above the trajectory voxel (±1 voxel in
--             i and j, between above_min and above_max metres higher): the
--             walker passed under a lintel.
--   'around': wall-sheet voxels lie on two opposite sides of the trajectory
--             voxel at trajectory height (within radius metres, k ± 2): the
--             walker passed between two door jambs. Azimuths are binned into
--             `sectors` sectors; a pair of opposite occupied sectors is the
--             "azimuths differ by ≈ π" test of the thesis.
-- Long runs of 'around' candidates (a narrow corridor) are rejected later,
-- where the trajectory order is known (src/doors).
CREATE OR REPLACE FUNCTION indoor.door_candidates(
    ds         integer,                      -- dataset id
    above_min  double precision DEFAULT 0.3, -- m above the scanner where a lintel may start
    above_max  double precision DEFAULT 1.6, -- m above the scanner where the search stops
    radius     double precision DEFAULT 0.7, -- m around the scanner for door jambs
    sectors    integer DEFAULT 16            -- azimuth bins for the opposite-sides test
) RETURNS TABLE (i integer, j integer, k integer, method text)
LANGUAGE sql STABLE AS $$
    WITH g AS (
        SELECT voxel_size AS s FROM indoor.dataset WHERE id = ds
    ),
    -- 'above': trajectory voxels with a wall-sheet voxel over them.
    above AS (
        SELECT DISTINCT t.i, t.j, t.k
        FROM indoor.trajectory_voxel t, g
        JOIN indoor.wall_voxel w ON w.dataset_id = ds
        WHERE t.dataset_id = ds
          AND w.i BETWEEN t.i - 1 AND t.i + 1
          AND w.j BETWEEN t.j - 1 AND t.j + 1
          AND w.k BETWEEN t.k + ceil(above_min / g.s)::int AND t.k + ceil(above_max / g.s)::int
    ),
    -- Wall-sheet voxels near each trajectory voxel at its height, by azimuth sector.
    near AS (
        SELECT DISTINCT t.i, t.j, t.k,
               mod(floor((atan2(w.j - t.j, w.i - t.i) + pi()) / (2 * pi()) * sectors)::int, sectors) AS sector
        FROM indoor.trajectory_voxel t, g
        JOIN indoor.wall_voxel w ON w.dataset_id = ds
        WHERE t.dataset_id = ds
          AND w.i BETWEEN t.i - ceil(radius / g.s)::int AND t.i + ceil(radius / g.s)::int
          AND w.j BETWEEN t.j - ceil(radius / g.s)::int AND t.j + ceil(radius / g.s)::int
          AND w.k BETWEEN t.k - 2 AND t.k + 2
          AND (w.i - t.i)::float8 ^ 2 + (w.j - t.j)::float8 ^ 2 <= (radius / g.s) ^ 2
          AND (w.i, w.j) <> (t.i, t.j)
    ),
    -- 'around': two occupied sectors half a turn apart.
    around AS (
        SELECT DISTINCT a.i, a.j, a.k
        FROM near a
        JOIN near b ON (b.i, b.j, b.k) = (a.i, a.j, a.k)
                   AND b.sector = mod(a.sector + sectors / 2, sectors)
    )
    SELECT i, j, k,
           CASE WHEN bool_or(m = 'above') AND bool_or(m = 'around') THEN 'both'
                WHEN bool_or(m = 'above') THEN 'above' ELSE 'around' END
    FROM (SELECT i, j, k, 'above' AS m FROM above
          UNION ALL
          SELECT i, j, k, 'around' FROM around) c
    GROUP BY i, j, k
$$;
COMMENT ON FUNCTION indoor.door_candidates(integer, double precision, double precision, double precision, integer) IS
  'Trajectory voxels under a wall sheet (above) or between opposite wall sheets (around), thesis §4.2.2. Parameters: dataset id, lintel search band above the scanner (m), jamb search radius (m), azimuth sectors.';

-- Door-voxel marking (§4.2.2, §5.2.4 / Figure 5.18): the floor voxels inside
-- each door's frame, plus a buffer, become barriers for the region growing so
-- that the rooms on either side really separate. The frame is the door's
-- opening: a segment of width_m + 2·margin along the wall (perpendicular to
-- the door normal) through the door centre, thickened by depth metres on each
-- side, from 0.3 m under to 0.3 m over the door's floor.
CREATE OR REPLACE FUNCTION indoor.mark_door_voxels(
    ds     integer,                       -- dataset id
    depth  double precision DEFAULT 0.25, -- m on each side of the wall line
    margin double precision DEFAULT 0.15  -- m added at each end of the opening
) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    n_rows integer;
BEGIN
    -- Clear earlier marks of this dataset.
    UPDATE indoor.voxel SET in_door = false WHERE dataset_id = ds AND in_door;
    -- Mark the voxels whose centre lies in a door frame. Centres follow from
    -- the keys (indoor.grid_center; a load stores no centres, V15), and each
    -- frame's box in keys lets the primary key find its few voxels.
    WITH g AS (
        SELECT origin_x AS ox, origin_y AS oy, origin_z AS oz, voxel_size AS s, srid FROM indoor.dataset WHERE id = ds
    ),
    frame AS (
        SELECT f.area, f.z,
               floor((ST_XMin(f.area) - g.ox) / g.s)::integer AS i0, floor((ST_XMax(f.area) - g.ox) / g.s)::integer AS i1,
               floor((ST_YMin(f.area) - g.oy) / g.s)::integer AS j0, floor((ST_YMax(f.area) - g.oy) / g.s)::integer AS j1,
               floor((f.z - 0.3 - g.oz) / g.s)::integer AS k0, floor((f.z + 0.3 - g.oz) / g.s)::integer AS k1
        FROM g, (
            SELECT ST_SetSRID(ST_Buffer(
                     ST_MakeLine(
                       ST_MakePoint(ST_X(d.geom) - d.normal_y * (d.width_m / 2 + margin), ST_Y(d.geom) + d.normal_x * (d.width_m / 2 + margin)),
                       ST_MakePoint(ST_X(d.geom) + d.normal_y * (d.width_m / 2 + margin), ST_Y(d.geom) - d.normal_x * (d.width_m / 2 + margin))),
                     depth, 'endcap=flat'), ST_SRID(d.geom)) AS area,
                   ST_Z(d.geom) AS z
            FROM indoor.door d
            WHERE d.dataset_id = ds AND d.width_m IS NOT NULL AND d.normal_x IS NOT NULL
        ) f
    )
    UPDATE indoor.voxel v SET in_door = true
    FROM frame f, g
    WHERE v.dataset_id = ds
      AND v.i BETWEEN f.i0 AND f.i1 AND v.j BETWEEN f.j0 AND f.j1 AND v.k BETWEEN f.k0 AND f.k1
      AND ST_Z(indoor.grid_center(g.ox, g.oy, g.oz, g.s, g.srid, v.i, v.j, v.k)) BETWEEN f.z - 0.3 AND f.z + 0.3
      AND ST_Intersects(indoor.grid_center(g.ox, g.oy, g.oz, g.s, g.srid, v.i, v.j, v.k), f.area);
    GET DIAGNOSTICS n_rows = ROW_COUNT;
    RETURN n_rows;
END
$$;
COMMENT ON FUNCTION indoor.mark_door_voxels(integer, double precision, double precision) IS
  'Marks voxel.in_door for floor voxels in each door frame plus a buffer (thesis §4.2.2, §5.2.4). Returns the number of voxels marked.';

-- Cluster merging (§4.3.1, Algorithm 4.2), run to a fixpoint: two clusters of
-- the same surface whose voxels are 4-neighbours in xy and differ by at most
-- one voxel in height belong to one space (a floor split by noise or by a
-- height slice). Clusters are never merged across a door voxel because door
-- voxels carry no cluster. Each round relabels every cluster to the smallest
-- id it touches; rounds stop when nothing changes.
CREATE OR REPLACE FUNCTION indoor.merge_clusters(ds integer) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    changed integer;
    rounds  integer := 0;
BEGIN
    -- Work on a keyed copy of the clustered voxels (small next to indoor.voxel).
    DROP TABLE IF EXISTS _il_cv;
    CREATE TEMP TABLE _il_cv ON COMMIT DROP AS
        SELECT i, j, k, surface, cluster_id FROM indoor.voxel WHERE dataset_id = ds AND cluster_id IS NOT NULL;
    CREATE INDEX ON _il_cv (i, j, k);
    ANALYZE _il_cv;
    LOOP
        -- The smallest neighbouring cluster id of each cluster (4-neighbours, same surface, |Δk| ≤ 1).
        WITH touch AS (
            SELECT a.cluster_id AS c, min(b.cluster_id) AS m
            FROM _il_cv a
            CROSS JOIN (VALUES (1, 0), (-1, 0), (0, 1), (0, -1)) o(di, dj)
            JOIN _il_cv b
              ON b.i = a.i + o.di AND b.j = a.j + o.dj
             AND b.k BETWEEN a.k - 1 AND a.k + 1
             AND b.cluster_id < a.cluster_id
             AND b.surface IS NOT DISTINCT FROM a.surface
            GROUP BY a.cluster_id
        )
        -- Relabel each such cluster to that id.
        UPDATE _il_cv v SET cluster_id = t.m
        FROM touch t
        WHERE v.cluster_id = t.c;
        GET DIAGNOSTICS changed = ROW_COUNT;
        rounds := rounds + 1;
        EXIT WHEN changed = 0 OR rounds > 100;
    END LOOP;
    -- Write the merged labels back where they changed.
    UPDATE indoor.voxel v SET cluster_id = c.cluster_id
    FROM _il_cv c
    WHERE v.dataset_id = ds AND (v.i, v.j, v.k) = (c.i, c.j, c.k) AND v.cluster_id <> c.cluster_id;
    DROP TABLE _il_cv;
    RETURN rounds;
END
$$;
COMMENT ON FUNCTION indoor.merge_clusters(integer) IS
  'Merges clusters of one surface that touch within one voxel of height, to a fixpoint (thesis §4.3.1, Algorithm 4.2). Returns the number of rounds.';

-- The two spaces of each door (§4.3.2): on each side of the door line (by the
-- sign along the door normal), the merged cluster (a space's id is its
-- cluster's id) with the most walkable voxels within reach metres of the
-- door centre.
CREATE OR REPLACE FUNCTION indoor.assign_door_spaces(
    ds    integer,                      -- dataset id
    reach double precision DEFAULT 0.65 -- m from the door centre
) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    n_rows integer;
BEGIN
    WITH side AS (
        -- Walkable voxels near the door with the side they are on.
        SELECT d.id AS door, v.cluster_id AS space,
               sign((ST_X(v.geom) - ST_X(d.geom)) * d.normal_x + (ST_Y(v.geom) - ST_Y(d.geom)) * d.normal_y) AS s,
               count(*) AS n
        FROM indoor.door d
        JOIN indoor.voxel v ON v.dataset_id = ds
         AND v.cluster_id IS NOT NULL
         AND ST_DWithin(v.geom, d.geom, reach)
         AND abs(ST_Z(v.geom) - ST_Z(d.geom)) < 0.5
        WHERE d.dataset_id = ds
        GROUP BY 1, 2, 3
    ),
    best AS (
        -- The most-voxel space per side.
        SELECT DISTINCT ON (door, s) door, s, space FROM side WHERE s <> 0 ORDER BY door, s, n DESC, space
    )
    UPDATE indoor.door d
    SET space_a = (SELECT space FROM best b WHERE b.door = d.id AND b.s < 0),
        space_b = (SELECT space FROM best b WHERE b.door = d.id AND b.s > 0)
    WHERE d.dataset_id = ds;
    GET DIAGNOSTICS n_rows = ROW_COUNT;
    RETURN n_rows;
END
$$;
COMMENT ON FUNCTION indoor.assign_door_spaces(integer, double precision) IS
  'Sets door.space_a/space_b to the space on each side of the door (thesis §4.3.2).';

-- The thick-wall connectivity graph (§4.3.2): one node per space (at its
-- interior point, stored by the spaces stage in space.node_x/node_y), one per
-- door, one per stair end; an edge from each door to each of its spaces, and
-- from each stair end to its stair space and to the floor space it leads to.
-- Edge cost is the straight length; wheelchair is false at narrow or low doors,
-- on stairs and on slopes steeper than max_gradient (§4.3.4).
CREATE OR REPLACE FUNCTION indoor.build_connectivity(
    ds           integer,                       -- dataset id
    min_width    double precision DEFAULT 0.80, -- m, narrower doors are not wheelchair accessible
    min_height   double precision DEFAULT 1.90, -- m, lower doors are not wheelchair accessible
    max_gradient double precision DEFAULT 0.08333333333333333 -- rise/run, steeper slopes are not (1:12)
) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    n_rows integer;
BEGIN
    -- Replace an earlier connectivity graph of this dataset.
    DELETE FROM indoor.edge WHERE dataset_id = ds AND graph = 'connectivity';
    DELETE FROM indoor.node WHERE dataset_id = ds AND graph = 'connectivity';
    -- Space nodes: the interior point of each space, at floor level.
    INSERT INTO indoor.node (dataset_id, id, graph, kind, space_id, geom)
    SELECT ds, s.id, 'connectivity', 'space', s.id, s.node_geom
    FROM indoor.space s WHERE s.dataset_id = ds AND s.node_geom IS NOT NULL;
    -- Door nodes: the door centre at floor level (ids after the spaces').
    INSERT INTO indoor.node (dataset_id, id, graph, kind, space_id, door_id, geom)
    SELECT ds, 100000 + d.id, 'connectivity', 'door', NULL, d.id, d.geom
    FROM indoor.door d WHERE d.dataset_id = ds;
    -- Stair-end nodes (top and bottom of each stair/slope flight).
    INSERT INTO indoor.node (dataset_id, id, graph, kind, space_id, geom)
    SELECT ds, 200000 + e.id, 'connectivity', 'stair', e.stair_space, e.geom
    FROM indoor.stair_end e WHERE e.dataset_id = ds;
    -- Door–space edges.
    INSERT INTO indoor.edge (dataset_id, id, graph, source, target, cost, reverse_cost, wheelchair, geom)
    SELECT ds, row_number() OVER (ORDER BY d.id, s.id), 'connectivity', 100000 + d.id, s.id,
           ST_3DLength(ST_MakeLine(d.geom, s.node_geom)), ST_3DLength(ST_MakeLine(d.geom, s.node_geom)),
           coalesce(d.width_m >= min_width, true) AND coalesce(d.height_m >= min_height, true) AND s.kind <> 'stair',
           ST_MakeLine(d.geom, s.node_geom)
    FROM indoor.door d
    JOIN indoor.space s ON s.dataset_id = ds AND s.id IN (d.space_a, d.space_b) AND s.node_geom IS NOT NULL
    WHERE d.dataset_id = ds;
    -- Stair-end edges: to the stair space and to the space it leads to. Open to
    -- wheelchairs on a slope whose gradient (rise over run from its lowest to
    -- its highest end) is at most max_gradient, never on a stair.
    INSERT INTO indoor.edge (dataset_id, id, graph, source, target, cost, reverse_cost, wheelchair, geom)
    WITH flight AS (
        SELECT x.id,
               (SELECT (ST_Z(hi.geom) - ST_Z(lo.geom)) / nullif(ST_Distance(ST_Force2D(hi.geom), ST_Force2D(lo.geom)), 0)
                FROM (SELECT geom FROM indoor.stair_end WHERE dataset_id = ds AND stair_space = x.id ORDER BY ST_Z(geom), id LIMIT 1) lo,
                     (SELECT geom FROM indoor.stair_end WHERE dataset_id = ds AND stair_space = x.id ORDER BY ST_Z(geom) DESC, id LIMIT 1) hi
               ) AS gradient
        FROM indoor.space x WHERE x.dataset_id = ds AND x.kind = 'slope'
    )
    SELECT ds, 100000 + row_number() OVER (ORDER BY e.id, s.id), 'connectivity', 200000 + e.id, s.id,
           ST_3DLength(ST_MakeLine(e.geom, s.node_geom)), ST_3DLength(ST_MakeLine(e.geom, s.node_geom)),
           s.kind <> 'stair' AND (SELECT kind FROM indoor.space x WHERE x.dataset_id = ds AND x.id = e.stair_space) <> 'stair'
               AND coalesce(f.gradient <= max_gradient, true),
           ST_MakeLine(e.geom, s.node_geom)
    FROM indoor.stair_end e
    LEFT JOIN flight f ON f.id = e.stair_space
    JOIN indoor.space s ON s.dataset_id = ds AND s.id IN (e.stair_space, e.floor_space) AND s.node_geom IS NOT NULL
    WHERE e.dataset_id = ds;
    SELECT count(*) INTO n_rows FROM indoor.edge WHERE dataset_id = ds AND graph = 'connectivity';
    RETURN n_rows;
END
$$;
COMMENT ON FUNCTION indoor.build_connectivity(integer, double precision, double precision, double precision) IS
  'Rebuilds the thick-wall connectivity graph (graph = connectivity) from spaces, doors and stair ends (thesis §4.3.2). Returns the number of edges.';

-- Landings and vestibules (§4.3.2; OGC 14-005r5 §7.2.3: spaces for moving
-- between other spaces are TransitionSpaces): a room or hall is a
-- TransitionSpace when two or more stair or slope ends lead to it and no door
-- does (a landing between two flights), or when a stair end leads to it and
-- its floor is at most vestibule_max_area (a stair's vestibule). Corridors,
-- stairs and slopes are TransitionSpaces by kind; every other space is a
-- GeneralSpace. Returns the number of landings and vestibules.
CREATE OR REPLACE FUNCTION indoor.mark_transition_spaces(
    ds                 integer,                      -- dataset id
    vestibule_max_area double precision DEFAULT 10.0 -- m², larger rooms a stair leads to stay GeneralSpaces
) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    n_rows integer;
BEGIN
    -- Every space starts with the class of its kind.
    UPDATE indoor.space s
    SET class = CASE WHEN s.kind IN ('corridor', 'stair', 'slope') THEN 'TransitionSpace' ELSE 'GeneralSpace' END
    WHERE s.dataset_id = ds;
    -- Rooms and halls that a stair or slope end leads to, with their doors
    -- counted: landings and vestibules become TransitionSpaces.
    WITH reached AS (
        SELECT e.floor_space AS id, count(*) AS n_ends, bool_or(f.kind = 'stair') AS by_stair
        FROM indoor.stair_end e
        JOIN indoor.space f ON f.dataset_id = ds AND f.id = e.stair_space
        WHERE e.dataset_id = ds AND e.floor_space IS NOT NULL AND e.floor_space <> e.stair_space
        GROUP BY e.floor_space
    )
    UPDATE indoor.space s SET class = 'TransitionSpace'
    FROM reached r
    WHERE s.dataset_id = ds AND s.id = r.id AND s.kind IN ('room', 'hall')
      AND ((r.n_ends >= 2
            AND NOT EXISTS (SELECT 1 FROM indoor.door d WHERE d.dataset_id = ds AND s.id IN (d.space_a, d.space_b)))
           OR (r.by_stair AND s.area_m2 <= vestibule_max_area));
    GET DIAGNOSTICS n_rows = ROW_COUNT;
    RETURN n_rows;
END
$$;
COMMENT ON FUNCTION indoor.mark_transition_spaces(integer, double precision) IS
  'Sets space.class: TransitionSpace for corridors, stairs, slopes, landings (reached by two or more stair/slope ends and no door) and stair vestibules (reached by a stair end, at most vestibule_max_area m²), else GeneralSpace (thesis §4.3.2, OGC 14-005r5). Returns the number of landings and vestibules.';

-- The connectivity graph again for a dataset named by the analyst, with the
-- accessibility thresholds the dataset was processed with (§4.3.2, §4.3.4).
CREATE OR REPLACE FUNCTION indoor.rebuild_connectivity(dataset text) RETURNS integer
LANGUAGE sql AS $$
    SELECT indoor.build_connectivity(
        d.id,
        coalesce((d.params->'access'->>'min_door_width')::float8, 0.80),
        coalesce((d.params->'access'->>'min_door_height')::float8, 1.90),
        coalesce((d.params->'access'->>'max_ramp_gradient')::float8, 1.0 / 12))
    FROM indoor.dataset d WHERE d.name = dataset
$$;
COMMENT ON FUNCTION indoor.rebuild_connectivity(text) IS
  'Rebuilds the connectivity graph of the named dataset from its spaces, doors and stair ends with its own access parameters (thesis §4.3.2). Returns the number of edges; NULL for an unknown dataset.';

-- The Subspaces table of §5.2.8 (Figure 5.27) as a view: every node of the
-- navigation graph inside a space (subspace or space node) with the space it
-- belongs to and the array of its neighbours (door, stair or subspace nodes).
CREATE VIEW indoor.subspace AS
SELECT n.dataset_id, n.id, n.space_id, n.kind, n.geom,
       array(SELECT CASE WHEN e.source = n.id THEN e.target ELSE e.source END
             FROM indoor.edge e
             WHERE e.dataset_id = n.dataset_id AND e.graph = 'navigation' AND n.id IN (e.source, e.target)
             ORDER BY 1) AS neighbours
FROM indoor.node n
WHERE n.graph = 'navigation' AND n.kind IN ('subspace', 'space');
COMMENT ON VIEW indoor.subspace IS
  'Subspaced nodes with their space and neighbours (thesis §5.2.8, Figure 5.27).';
