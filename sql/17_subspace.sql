-- indoorload stage `subspace` (src/pipeline.rs Stage::Subspace): the
-- Subspaces table of the navigation graph (§5.2.8).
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

-- Step: stage `subspace`, the navigation graph's Subspaces table (§5.2.8).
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
