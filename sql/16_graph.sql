-- indoorload stage `graph` (src/pipeline.rs Stage::Graph): the thick-wall
-- connectivity graph and the spaces' classes (§4.3.2, §4.3.4).
--
-- Every function takes the dataset id first and works on that dataset only;
-- the Rust pipeline calls them inside its one transaction, an analyst can
-- call them by hand (`SELECT * FROM indoor.door_candidates(1)`) with other
-- parameters to see what changes. Voxel keys (i, j, k) are integer indices
-- on the dataset's grid (indoor.dataset.origin_*, voxel_size).

-- The tables of the extraction stages (indoor.space.node_geom, indoor.stair_end)
-- were created by migration V2 (migrations/V2__extraction.sql). This file holds
-- functions and views only: src/db/lifecycle/install.rs installs it again whenever its
-- text changes; tables change only through a new migration (migrations/README.md).

-- Step: stage `graph`, the connectivity graph (§4.3.2, §4.3.4).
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

-- Step: stage `graph`, TransitionSpaces after the connectivity graph (§4.3.2).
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

-- Step: stage `graph`, the connectivity graph again by hand (§4.3.2, §4.3.4).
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
