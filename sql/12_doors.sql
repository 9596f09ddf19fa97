-- indoorload stage `doors` (src/pipeline.rs Stage::Doors): door candidates
-- (§4.2.2) and door-voxel marking (§4.2.2, §5.2.4).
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

-- Step: stage `doors`, door candidates (§4.2.2, first step of door detection).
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

-- Step: stage `doors`, door-voxel marking (§4.2.2, §5.2.4, last step of door detection).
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
