//! Writers of the extraction's tables (inside the caller's transaction):
//! `indoor.door`, the walkable flags of `indoor.voxel` and the trajectory's
//! surfaces, `indoor.stair_end`. Bulk rows by binary COPY; the SQL joins
//! run set-based.

use std::collections::{HashMap, HashSet};

use tokio_postgres::Transaction;

use super::copy::CopyWriter;
use super::read::ExtractionInput;
use super::{DbError, QueryContext};
use crate::doors::DoorFound;
use crate::grid::VoxelKey;
use crate::walkable::{self, StairEnd, Surface};

/// The doors found, ids from 1 in order, into `indoor.door`.
pub async fn write_doors(tx: &Transaction<'_>, input: &ExtractionInput, doors: &[DoorFound]) -> Result<(), DbError> {
    let cols = ["dataset_id", "id", "geom", "width_m", "height_m", "method", "normal_x", "normal_y", "n_crossings"];
    let mut w = CopyWriter::start(tx, "indoor.door", &cols).await.what("COPY into door")?;
    for (n, d) in doors.iter().enumerate() {
        w.row(9);
        w.i32(input.id);
        w.i32(n as i32 + 1);
        w.point_z(input.srid, d.center);
        w.f64(d.width);
        w.f64(d.height);
        w.text(d.method.as_str());
        w.f64(d.normal[0]);
        w.f64(d.normal[1]);
        w.i32(d.crossings as i32);
    }
    w.finish().await.what("COPY into door")?;
    Ok(())
}

/// The walkable voxels (surface, cluster) and the dynamic ones into
/// `indoor.voxel`, the surface of every trajectory sample into `indoor.trajectory`.
pub async fn write_walkable(
    tx: &Transaction<'_>,
    id: i32,
    walk: &walkable::Walkable,
    clusters: &HashMap<VoxelKey, i32>,
    dynamic: &HashSet<VoxelKey>,
    surfaces: &[Surface],
) -> Result<(), DbError> {
    tx.batch_execute(
            "CREATE TEMP TABLE _il_walk (i integer, j integer, k integer, surface text, cluster_id integer, dynamic boolean) ON COMMIT DROP;
             CREATE TEMP TABLE _il_trajsurf (seq integer, surface text) ON COMMIT DROP;",
        )
        .await.what("creating temp tables")?;
    let mut w = CopyWriter::start(tx, "_il_walk", &["i", "j", "k", "surface", "cluster_id", "dynamic"]).await.what("COPY walkable")?;
    for (k, s) in walk {
        w.row(6);
        w.i32(k.0);
        w.i32(k.1);
        w.i32(k.2);
        w.text(s.as_str());
        w.opt_i32(clusters.get(k).copied());
        w.bool(false);
        w.maybe_flush().await.what("COPY walkable")?;
    }
    for k in dynamic {
        w.row(6);
        w.i32(k.0);
        w.i32(k.1);
        w.i32(k.2);
        w.null();
        w.null();
        w.bool(true);
        w.maybe_flush().await.what("COPY walkable")?;
    }
    w.finish().await.what("COPY walkable")?;
    // Walkable voxels: surface and cluster (§2.2.2, §4.3.1); dynamic voxels (§5.2.1).
    tx.execute(
            "UPDATE indoor.voxel v SET walkable = w.surface IS NOT NULL, surface = w.surface, cluster_id = w.cluster_id, dynamic = w.dynamic
             FROM _il_walk w WHERE v.dataset_id = $1 AND (v.i, v.j, v.k) = (w.i, w.j, w.k)",
            &[&id],
        )
        .await.what("marking walkable voxels")?;
    let mut w = CopyWriter::start(tx, "_il_trajsurf", &["seq", "surface"]).await.what("COPY trajectory surfaces")?;
    for (n, s) in surfaces.iter().enumerate() {
        w.row(2);
        w.i32(n as i32);
        w.text(s.as_str());
        w.maybe_flush().await.what("COPY trajectory surfaces")?;
    }
    w.finish().await.what("COPY trajectory surfaces")?;
    tx.execute(
            "UPDATE indoor.trajectory t SET surface = s.surface FROM _il_trajsurf s WHERE t.dataset_id = $1 AND t.seq = s.seq AND t.surface IS DISTINCT FROM s.surface",
            &[&id],
        )
        .await.what("marking trajectory surfaces")?;
    Ok(())
}

/// The stair ends, ids from 1 in order, into `indoor.stair_end`, each with its
/// stair space and floor space (nearest voxels, by SQL).
pub async fn write_stair_ends(tx: &Transaction<'_>, input: &ExtractionInput, ends: &[StairEnd]) -> Result<(), DbError> {
    tx.batch_execute("CREATE TEMP TABLE _il_stair_end (id integer, surface text, \"end\" text, geom geometry, approach geometry) ON COMMIT DROP").await.what("creating temp tables")?;
    let cols = ["id", "surface", "\"end\"", "geom", "approach"];
    let mut w = CopyWriter::start(tx, "_il_stair_end", &cols).await.what("COPY stair ends")?;
    for (n, e) in ends.iter().enumerate() {
        w.row(5);
        w.i32(n as i32 + 1);
        w.text(e.surface.as_str());
        w.text(if e.top { "top" } else { "bottom" });
        w.point_z(input.srid, e.at);
        w.point_z(input.srid, e.approach);
    }
    w.finish().await.what("COPY stair ends")?;
    // The stair space is the stair/slope space with walkable voxels nearest the end;
    // the floor space the nearest floor space beside it (both by SQL on the voxels).
    tx.execute(
            "INSERT INTO indoor.stair_end (dataset_id, id, stair_space, floor_space, \"end\", geom, approach)
             SELECT $1, p.id,
               (SELECT v.space_id FROM indoor.voxel v WHERE v.dataset_id = $1 AND v.space_id IS NOT NULL AND v.surface = p.surface
                  AND ST_DWithin(v.geom, p.geom, 1.5) ORDER BY ST_3DDistance(v.geom, p.geom) LIMIT 1),
               (SELECT v.space_id FROM indoor.voxel v WHERE v.dataset_id = $1 AND v.space_id IS NOT NULL AND v.surface = 'floor'
                  AND ST_DWithin(v.geom, p.geom, 1.5) AND abs(ST_Z(v.geom) - ST_Z(p.geom)) < 0.3 ORDER BY ST_3DDistance(v.geom, p.geom) LIMIT 1),
               p.\"end\", p.geom, p.approach
             FROM _il_stair_end p
             WHERE EXISTS (SELECT 1 FROM indoor.voxel v WHERE v.dataset_id = $1 AND v.space_id IS NOT NULL AND v.surface = p.surface AND ST_DWithin(v.geom, p.geom, 1.5))
             ORDER BY p.id",
            &[&input.id],
        )
        .await.what("writing stair ends")?;
    Ok(())
}
