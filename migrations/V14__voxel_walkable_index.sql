-- V14: the voxels' spatial index covers the walkable voxels only (issue 13).
--
-- Every occupied voxel had a GiST entry on `geom`, built at the end of each
-- load: 2.5 s of one core for the 1.1 M voxels of a 5 M-point cloud, the
-- longest step after the COPY. Nothing searches the occupied voxels by
-- place: the extraction finds voxels by key (i, j, k), and what searches by
-- place (the stair ends' spaces, QGIS's walkable_voxels layer) asks for
-- walkable voxels only. A load now builds an empty index (no voxel is
-- walkable yet); the walkable stage adds its voxels as it marks them.
-- A spatial query over all voxels still works (a scan of the dataset's
-- partition) or goes by key ranges through the primary key.

DROP INDEX indoor.voxel_geom;
CREATE INDEX voxel_geom ON indoor.voxel USING gist (geom) WHERE walkable;
COMMENT ON INDEX indoor.voxel_geom IS 'Walkable voxels by place (stair ends, the walkable_voxels layer); all voxels go by key (i, j, k).';
