-- indoorload stage `spaces` (src/pipeline.rs Stage::Spaces): the doors' two
-- spaces (§4.3.2).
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

-- Step: stage `spaces`, the doors' two spaces (§4.3.2), before the space polygons.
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
