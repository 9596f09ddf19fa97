-- indoorload voxel grid helpers used by the extraction steps: the centre of
-- a voxel from its key (§2.2.1).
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

-- Step: voxel grid (§2.2.1), used by every stage that needs a voxel centre.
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

-- Step: voxel grid (§2.2.1), used by every stage that needs a voxel centre.
-- The centre of voxel (i, j, k) of dataset ds, for any voxel: indoor.voxel
-- stores it (geom) on walkable voxels only (V15).
--   SELECT v.*, indoor.voxel_center(v.dataset_id, v.i, v.j, v.k) FROM indoor.voxel v WHERE v.dataset_id = 1;
CREATE OR REPLACE FUNCTION indoor.voxel_center(ds integer, i integer, j integer, k integer) RETURNS geometry
LANGUAGE sql STABLE PARALLEL SAFE AS $$
    SELECT indoor.grid_center(d.origin_x, d.origin_y, d.origin_z, d.voxel_size, d.srid, i, j, k) FROM indoor.dataset d WHERE d.id = ds
$$;
COMMENT ON FUNCTION indoor.voxel_center(integer, integer, integer, integer) IS
  'Centre (PointZ, dataset SRID) of voxel (i, j, k) of dataset ds; indoor.voxel.geom holds it for walkable voxels only.';
