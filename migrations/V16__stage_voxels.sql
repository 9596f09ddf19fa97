-- V16: what one extraction stage hands to a later one, stored, so that
-- `process --from STAGE` starts at STAGE itself.
--
-- Most of it already has a home in the contract's tables (the wall sheets
-- in wall_voxel, the walkable floor and the moving objects in voxel, the
-- doors in door). Two sets of voxels had none:
--   'component': the walkable components of the clusters stage (§4.3.1),
--                value = component id, before the leaks stage cuts them;
--   'leak_cut':  walkable voxels the leaks stage took out of every space
--                (barriers of the spaces' footprints), value NULL.
CREATE TABLE indoor.stage_voxel (
    dataset_id integer NOT NULL,
    kind       text    NOT NULL CHECK (kind IN ('component', 'leak_cut')),
    i          integer NOT NULL,
    j          integer NOT NULL,
    k          integer NOT NULL,
    value      integer,
    PRIMARY KEY (dataset_id, kind, i, j, k)
);
COMMENT ON TABLE indoor.stage_voxel IS
  'Voxel sets one extraction stage stores for a later one (process --from): walkable components of the clusters stage (kind component, value = component), voxels the leaks stage cut (kind leak_cut).';
