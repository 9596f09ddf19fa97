-- Storeys (issue 15; tables: migrations/V12__storeys.sql, rule: src/storeys/mod.rs):
-- the storey of a height, and the storey references of one dataset's rows.
-- Reinstalled by src/db/lifecycle/install.rs whenever this file changes.

-- The storey of dataset ds whose band holds floor-level height z.
CREATE OR REPLACE FUNCTION indoor.storey_at(ds integer, z double precision)
RETURNS integer
LANGUAGE sql STABLE STRICT
AS $$
  SELECT s.id FROM indoor.storey s WHERE s.dataset_id = ds AND z >= s.z_min AND z < s.z_max
$$;
COMMENT ON FUNCTION indoor.storey_at(integer, double precision) IS
  'storey_at(dataset_id, z) -> the id of the storey whose height band [z_min, z_max) holds z (issue 15).';

-- Set the storey references of every space, door, stair end, node and edge of
-- dataset ds from its indoor.storey rows (written before, by src/db/io/storeys.rs).
CREATE OR REPLACE FUNCTION indoor.assign_storeys(ds integer)
RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    n integer;
BEGIN
    SELECT count(*) INTO n FROM indoor.storey s WHERE s.dataset_id = ds;
    IF n = 0 THEN
        RAISE EXCEPTION 'indoor.assign_storeys: dataset % has no storeys', ds USING HINT = 'insert its indoor.storey rows first';
    END IF;
    -- Doors, stair ends and nodes: the band holding their floor-level height.
    UPDATE indoor.door d SET storey = s.id FROM indoor.storey s
    WHERE d.dataset_id = ds AND s.dataset_id = ds AND ST_Z(d.geom) >= s.z_min AND ST_Z(d.geom) < s.z_max;
    UPDATE indoor.stair_end e SET storey = s.id FROM indoor.storey s
    WHERE e.dataset_id = ds AND s.dataset_id = ds AND ST_Z(e.geom) >= s.z_min AND ST_Z(e.geom) < s.z_max;
    UPDATE indoor.node x SET storey = s.id FROM indoor.storey s
    WHERE x.dataset_id = ds AND s.dataset_id = ds AND ST_Z(x.geom) >= s.z_min AND ST_Z(x.geom) < s.z_max;
    -- Spaces: the band of their floor; a stair or ramp from the lowest storey
    -- of its ends and nodes (stair ends, nodes of both graphs in it) to the highest.
    UPDATE indoor.space sp SET storey = coalesce(r.lo, indoor.storey_at(ds, sp.floor_z)),
                               storey_to = coalesce(r.hi, indoor.storey_at(ds, sp.floor_z))
    FROM (
        SELECT x.id, min(t.storey) AS lo, max(t.storey) AS hi
        FROM indoor.space x
        LEFT JOIN LATERAL (
            SELECT e.storey FROM indoor.stair_end e WHERE e.dataset_id = ds AND e.stair_space = x.id
            UNION ALL
            SELECT nd.storey FROM indoor.node nd WHERE nd.dataset_id = ds AND nd.space_id = x.id
        ) t ON x.kind IN ('stair', 'slope')
        WHERE x.dataset_id = ds
        GROUP BY x.id) r
    WHERE sp.dataset_id = ds AND sp.id = r.id;
    -- Edges: from the lower end's storey to the upper end's.
    UPDATE indoor.edge ed SET storey = least(a.storey, b.storey), storey_to = greatest(a.storey, b.storey)
    FROM indoor.node a, indoor.node b
    WHERE ed.dataset_id = ds AND a.dataset_id = ds AND b.dataset_id = ds AND a.id = ed.source AND b.id = ed.target;
    RETURN n;
END
$$;
COMMENT ON FUNCTION indoor.assign_storeys(integer) IS
  'assign_storeys(dataset_id) -> number of storeys. Sets storey (and storey_to for stairs, ramps and edges) on the dataset''s spaces, doors, stair ends, nodes and edges from its indoor.storey height bands (issue 15).';
