//! Where the artefacts one stage hands to the next are stored, and read
//! back when a run starts later ([`super::context`]): the flags and
//! surfaces of `indoor.voxel` and `indoor.trajectory`, the door lines of
//! `indoor.door`, the stage voxels of `indoor.stage_voxel` (V16), the leak
//! report of `indoor.dataset.stats`; and what each stage clears before it
//! runs again ([`clear_from`]).

use std::collections::{HashMap, HashSet};

use tokio_postgres::Transaction;

use crate::db::copy::CopyWriter;
use crate::db::{DbError, QueryContext, dataset};
use crate::grid::VoxelKey;
use crate::stage::Stage;
use crate::leaks::LeakReport;
use crate::model::{Door, DoorLine};
use crate::walkable::{Surface, Walkable};

/// `indoor.stage_voxel.kind` of the walkable components (stage `clusters`; value: component id).
pub const COMPONENT: &str = "component";
/// `indoor.stage_voxel.kind` of the voxels the leak cutting took out of every space (stage `leaks`).
pub const LEAK_CUT: &str = "leak_cut";

fn surface_of(s: &str) -> Option<Surface> {
    match s {
        "floor" => Some(Surface::Floor),
        "stair" => Some(Surface::Stair),
        "slope" => Some(Surface::Slope),
        _ => None,
    }
}

/// The walkable floor of dataset `id` (voxel and surface).
pub async fn read_walkable(tx: &Transaction<'_>, id: i32) -> Result<Walkable, DbError> {
    let rows = tx
        .query("SELECT i, j, k, surface FROM indoor.voxel WHERE dataset_id = $1 AND walkable", &[&id])
        .await
        .what("reading the walkable floor")?;
    Ok(rows
        .iter()
        .filter_map(|r| surface_of(r.get::<_, Option<&str>>(3).unwrap_or("")).map(|s| ((r.get(0), r.get(1), r.get(2)), s)))
        .collect())
}

/// What the walker stood on at each trajectory sample, in order; `None`
/// when a sample has none (the walkable stage has not run on the dataset).
pub async fn read_trajectory_surfaces(tx: &Transaction<'_>, id: i32) -> Result<Option<Vec<Surface>>, DbError> {
    let rows = tx
        .query("SELECT surface FROM indoor.trajectory WHERE dataset_id = $1 ORDER BY seq", &[&id])
        .await
        .what("reading the trajectory's surfaces")?;
    Ok(rows.iter().map(|r| r.get::<_, Option<&str>>(0).and_then(surface_of)).collect())
}

/// The doors of dataset `id` as lines on the plan, in id order.
pub async fn read_door_lines(tx: &Transaction<'_>, id: i32) -> Result<Vec<DoorLine>, DbError> {
    Ok(crate::db::read::doors(tx, id).await?.iter().map(Door::line).collect())
}

/// The stage voxels of `kind` of dataset `id`, with their value (`-1` for none).
pub async fn read_stage_voxels(tx: &Transaction<'_>, id: i32, kind: &str) -> Result<HashMap<VoxelKey, i32>, DbError> {
    let rows = tx
        .query("SELECT i, j, k, value FROM indoor.stage_voxel WHERE dataset_id = $1 AND kind = $2", &[&id, &kind])
        .await
        .what(&format!("reading the {kind} voxels"))?;
    Ok(rows.iter().map(|r| ((r.get(0), r.get(1), r.get(2)), r.get::<_, Option<i32>>(3).unwrap_or(-1))).collect())
}

/// Store voxels of `kind` with their values (`None` for a plain set).
pub async fn write_stage_voxels<'k>(
    tx: &Transaction<'_>,
    id: i32,
    kind: &str,
    voxels: impl Iterator<Item = (&'k VoxelKey, Option<i32>)>,
) -> Result<(), DbError> {
    let what = format!("COPY {kind} voxels");
    let mut w = CopyWriter::start(tx, "indoor.stage_voxel", &["dataset_id", "kind", "i", "j", "k", "value"]).await.what(&what)?;
    for (k, value) in voxels {
        w.row(6);
        w.i32(id);
        w.text(kind);
        w.i32(k.0);
        w.i32(k.1);
        w.i32(k.2);
        w.opt_i32(value);
        w.maybe_flush().await.what(&what)?;
    }
    w.finish().await.what(&what)?;
    Ok(())
}

/// The cluster of every clustered walkable voxel into `indoor.voxel.cluster_id` (§4.3.1).
pub async fn write_clusters(tx: &Transaction<'_>, id: i32, clusters: &HashMap<VoxelKey, i32>) -> Result<(), DbError> {
    tx.batch_execute("CREATE TEMP TABLE _il_cluster (i integer, j integer, k integer, cluster_id integer) ON COMMIT DROP")
        .await
        .what("creating temp tables")?;
    let mut w = CopyWriter::start(tx, "_il_cluster", &["i", "j", "k", "cluster_id"]).await.what("COPY clusters")?;
    for (k, c) in clusters {
        w.row(4);
        w.i32(k.0);
        w.i32(k.1);
        w.i32(k.2);
        w.i32(*c);
        w.maybe_flush().await.what("COPY clusters")?;
    }
    w.finish().await.what("COPY clusters")?;
    tx.execute(
        "UPDATE indoor.voxel v SET cluster_id = c.cluster_id FROM _il_cluster c WHERE v.dataset_id = $1 AND (v.i, v.j, v.k) = (c.i, c.j, c.k)",
        &[&id],
    )
    .await
    .what("marking clusters")?;
    tx.batch_execute("DROP TABLE _il_cluster").await.what("dropping temp tables")?;
    Ok(())
}

/// The leak report the last run of the `leaks` stage recorded (empty when none did).
pub async fn read_leak_report(tx: &Transaction<'_>, id: i32) -> Result<LeakReport, DbError> {
    let row = tx.query_one("SELECT stats -> 'leaks' FROM indoor.dataset WHERE id = $1", &[&id]).await.what("reading the leak report")?;
    let v: Option<serde_json::Value> = row.get(0);
    Ok(v.and_then(|v| serde_json::from_value(v).ok()).unwrap_or_default())
}

/// What stage `s` stores of a dataset: rows of its own tables, and the columns of `indoor.voxel` it sets.
struct Stored {
    /// `DELETE` of these tables' rows (`table`, extra condition).
    rows: &'static [(&'static str, &'static str)],
    /// `indoor.voxel` columns it sets (`column = reset value`, `condition that it is set`).
    voxel: &'static [(&'static str, &'static str)],
}

fn stored(s: Stage) -> Stored {
    match s {
        Stage::Mat => Stored { rows: &[("mat_sheet", "")], voxel: &[] },
        Stage::Walkable => Stored {
            rows: &[],
            voxel: &[("walkable = false", "walkable"), ("surface = NULL", "surface IS NOT NULL"), ("dynamic = false", "dynamic"), ("geom = NULL", "walkable")],
        },
        Stage::Doors => Stored { rows: &[("door", "")], voxel: &[("in_door = false", "in_door")] },
        Stage::Clusters => Stored { rows: &[("stage_voxel", "AND kind = 'component'")], voxel: &[] },
        Stage::Leaks => Stored { rows: &[("stage_voxel", "AND kind = 'leak_cut'")], voxel: &[("cluster_id = NULL", "cluster_id IS NOT NULL")] },
        Stage::Spaces => Stored { rows: &[("space", "")], voxel: &[("space_id = NULL", "space_id IS NOT NULL")] },
        Stage::Graph => Stored { rows: &[("edge", ""), ("node", ""), ("stair_end", "")], voxel: &[] },
        Stage::Subspace => Stored { rows: &[("edge", "AND graph = 'navigation'"), ("node", "AND graph = 'navigation'")], voxel: &[] },
        // The storeys stage rewrites its own rows.
        Stage::Storeys => Stored { rows: &[], voxel: &[] },
    }
}

/// Remove what the stages from `from` on stored of dataset `id` (inside the
/// transaction; later stages first); the raw data and what earlier stages
/// stored stay.
pub async fn clear_from(tx: &Transaction<'_>, id: i32, from: Stage) -> Result<(), DbError> {
    let later: Vec<Stage> = Stage::ALL.iter().rev().copied().filter(|s| *s >= from).collect();
    if from <= Stage::Mat {
        // Rows, not partitions: dropping a partition would lock its parent (every
        // dataset's readers) until this transaction ends; readers see the old rows till then.
        for t in dataset::DERIVED_PARTITIONED {
            tx.execute(&format!("DELETE FROM indoor.{t} WHERE dataset_id = $1"), &[&id]).await.what("clearing derived partitions")?;
        }
    }
    for s in &later {
        for (t, cond) in stored(*s).rows {
            tx.execute(&format!("DELETE FROM indoor.{t} WHERE dataset_id = $1 {cond}"), &[&id]).await.what(&format!("clearing {t}"))?;
        }
    }
    // One pass over the dataset's voxels for every column the stages set.
    let cols: Vec<&(&str, &str)> = later.iter().flat_map(|s| stored(*s).voxel.iter()).collect();
    if !cols.is_empty() {
        let set: Vec<&str> = cols.iter().map(|c| c.0).collect();
        let mut when: Vec<&str> = cols.iter().map(|c| c.1).collect();
        when.dedup();
        tx.execute(&format!("UPDATE indoor.voxel SET {} WHERE dataset_id = $1 AND ({})", set.join(", "), when.join(" OR ")), &[&id])
            .await
            .what("resetting voxel flags")?;
    }
    Ok(())
}

/// The stage voxels of a map, for [`write_stage_voxels`].
pub fn valued(m: &HashMap<VoxelKey, i32>) -> impl Iterator<Item = (&VoxelKey, Option<i32>)> {
    m.iter().map(|(k, v)| (k, Some(*v)))
}

/// The stage voxels of a set, for [`write_stage_voxels`].
pub fn plain(s: &HashSet<VoxelKey>) -> impl Iterator<Item = (&VoxelKey, Option<i32>)> {
    s.iter().map(|k| (k, None))
}
