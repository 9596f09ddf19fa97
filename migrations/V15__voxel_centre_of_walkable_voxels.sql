-- V15: a voxel's centre is stored for walkable voxels only (issue 13).
--
-- Every occupied voxel carried its centre as a PointZ, 40 of its ~110
-- bytes: measured on the 1.14 M voxels of the 5 M-point bench cloud, the
-- voxel COPY took 0.92-0.96 s with the column and 0.63-0.65 s without it,
-- the table 169 MB against 132 MB. The centre follows from (i, j, k) and the
-- dataset's grid (indoor.voxel_center), and what reads it by place (the
-- stair ends' spaces, the walkable_voxels layer and its GiST index, V14)
-- reads walkable voxels only. So a load now leaves `geom` NULL, the
-- walkable stage sets it on the voxels it marks walkable, and a reset of
-- the extraction clears it again. Datasets loaded before V15 keep the
-- centres of their other voxels (nothing here rewrites their rows).

ALTER TABLE indoor.voxel ALTER COLUMN geom DROP NOT NULL;
COMMENT ON COLUMN indoor.voxel.geom IS
  'Centre of the voxel, set on walkable voxels (the walkable stage); NULL on the others. indoor.voxel_center(dataset_id, i, j, k) gives any voxel''s.';
