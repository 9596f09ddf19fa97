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
-- door centre. A side with none that near (a doorway as deep as a short
-- passage, its floor hidden by the leaf) takes the space of the nearest
-- walkable voxel on that side in front of the opening (within half its
-- width of the door's axis), up to far_reach metres.
DROP FUNCTION IF EXISTS indoor.assign_door_spaces(integer, double precision);
CREATE OR REPLACE FUNCTION indoor.assign_door_spaces(
    ds        integer,                      -- dataset id
    reach     double precision DEFAULT 0.65, -- m from the door centre
    far_reach double precision DEFAULT 1.45  -- m, for a side with nothing within reach
) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    n_rows integer;
BEGIN
    WITH near AS (
        -- Walkable voxels near the door: the side they are on, how far from
        -- the door centre, and how far from the door's axis along the opening.
        SELECT d.id AS door, v.cluster_id AS space,
               sign((ST_X(v.geom) - ST_X(d.geom)) * d.normal_x + (ST_Y(v.geom) - ST_Y(d.geom)) * d.normal_y) AS s,
               ST_Distance(v.geom, d.geom) AS dist,
               abs((ST_X(v.geom) - ST_X(d.geom)) * d.normal_y - (ST_Y(v.geom) - ST_Y(d.geom)) * d.normal_x) AS along,
               coalesce(d.width_m, 0.0) / 2.0 AS half_width
        FROM indoor.door d
        JOIN indoor.voxel v ON v.dataset_id = ds
         AND v.cluster_id IS NOT NULL
         AND ST_DWithin(v.geom, d.geom, greatest(reach, far_reach))
         AND abs(ST_Z(v.geom) - ST_Z(d.geom)) < 0.5
        WHERE d.dataset_id = ds
    ),
    best AS (
        -- The most-voxel space per side within reach.
        SELECT DISTINCT ON (door, s) door, s, space
        FROM (SELECT door, s, space, count(*) AS n FROM near WHERE dist <= reach AND s <> 0 GROUP BY 1, 2, 3) side
        ORDER BY door, s, n DESC, space
    ),
    beyond AS (
        -- Else the nearest walkable voxel's space in front of the opening, up to far_reach.
        SELECT DISTINCT ON (door, s) door, s, space
        FROM near WHERE s <> 0 AND along <= half_width AND dist <= far_reach
        ORDER BY door, s, dist, space
    )
    UPDATE indoor.door d
    SET space_a = coalesce((SELECT space FROM best b WHERE b.door = d.id AND b.s < 0),
                           (SELECT space FROM beyond b WHERE b.door = d.id AND b.s < 0)),
        space_b = coalesce((SELECT space FROM best b WHERE b.door = d.id AND b.s > 0),
                           (SELECT space FROM beyond b WHERE b.door = d.id AND b.s > 0))
    WHERE d.dataset_id = ds;
    GET DIAGNOSTICS n_rows = ROW_COUNT;
    RETURN n_rows;
END
$$;
COMMENT ON FUNCTION indoor.assign_door_spaces(integer, double precision, double precision) IS
  'Sets door.space_a/space_b to the space on each side of the door (thesis §4.3.2).';
