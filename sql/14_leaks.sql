-- indoorload stage `leaks` (src/pipeline.rs Stage::Leaks): cluster merging
-- (§4.3.1, Algorithm 4.2) after the leak cuts.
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

-- Step: stage `leaks`, cluster merging (§4.3.1, Algorithm 4.2), after the leak cuts.
-- Cluster merging (§4.3.1, Algorithm 4.2), run to a fixpoint: two clusters of
-- the same surface whose voxels are 4-neighbours in xy and differ by at most
-- one voxel in height belong to one space (a floor split by noise or by a
-- height slice). Clusters are never merged across a door voxel because door
-- voxels carry no cluster. Each round relabels every cluster to the smallest
-- id it touches; rounds stop when nothing changes.
CREATE OR REPLACE FUNCTION indoor.merge_clusters(ds integer) RETURNS integer
LANGUAGE plpgsql AS $$
DECLARE
    changed integer;
    rounds  integer := 0;
BEGIN
    -- Work on a keyed copy of the clustered voxels (small next to indoor.voxel).
    DROP TABLE IF EXISTS _il_cv;
    CREATE TEMP TABLE _il_cv ON COMMIT DROP AS
        SELECT i, j, k, surface, cluster_id FROM indoor.voxel WHERE dataset_id = ds AND cluster_id IS NOT NULL;
    CREATE INDEX ON _il_cv (i, j, k);
    ANALYZE _il_cv;
    LOOP
        -- The smallest neighbouring cluster id of each cluster (4-neighbours, same surface, |Δk| ≤ 1).
        WITH touch AS (
            SELECT a.cluster_id AS c, min(b.cluster_id) AS m
            FROM _il_cv a
            CROSS JOIN (VALUES (1, 0), (-1, 0), (0, 1), (0, -1)) o(di, dj)
            JOIN _il_cv b
              ON b.i = a.i + o.di AND b.j = a.j + o.dj
             AND b.k BETWEEN a.k - 1 AND a.k + 1
             AND b.cluster_id < a.cluster_id
             AND b.surface IS NOT DISTINCT FROM a.surface
            GROUP BY a.cluster_id
        )
        -- Relabel each such cluster to that id.
        UPDATE _il_cv v SET cluster_id = t.m
        FROM touch t
        WHERE v.cluster_id = t.c;
        GET DIAGNOSTICS changed = ROW_COUNT;
        rounds := rounds + 1;
        EXIT WHEN changed = 0 OR rounds > 100;
    END LOOP;
    -- Write the merged labels back where they changed.
    UPDATE indoor.voxel v SET cluster_id = c.cluster_id
    FROM _il_cv c
    WHERE v.dataset_id = ds AND (v.i, v.j, v.k) = (c.i, c.j, c.k) AND v.cluster_id <> c.cluster_id;
    DROP TABLE _il_cv;
    RETURN rounds;
END
$$;
COMMENT ON FUNCTION indoor.merge_clusters(integer) IS
  'Merges clusters of one surface that touch within one voxel of height, to a fixpoint (thesis §4.3.1, Algorithm 4.2). Returns the number of rounds.';
