//! Writers of the extraction's tables (inside the caller's transaction):
//! `mat_point`, `mat_sheet`, `wall_voxel`, `indoor.door`, the walkable flags
//! of `indoor.voxel` and the trajectory's surfaces, `indoor.stair_end`,
//! `indoor.space`, and the navigation graph's `indoor.node` / `indoor.edge`
//! rows. Bulk rows by binary COPY; the SQL joins run set-based.

use std::collections::{HashMap, HashSet};

use tokio_postgres::Transaction;

use super::copy::CopyWriter;
use super::read::ExtractionInput;
use crate::db::codec::ewkb;
use crate::db::io::tables as dataset;
use crate::db::{DbError, QueryContext};
use crate::doors::DoorFound;
use crate::grid::VoxelKey;
use crate::mat::MatOutput;
use crate::model::SpaceOut;
use crate::subspace::graph::NavGraph;
use crate::graph::StairEnd;
use crate::walkable::{self, Surface};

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
    // Walkable voxels: surface, cluster and centre (§2.2.2, §4.3.1; the centre is
    // stored for walkable voxels only, V15); dynamic voxels (§5.2.1).
    tx.execute(
            "UPDATE indoor.voxel v SET walkable = w.surface IS NOT NULL, surface = w.surface, cluster_id = w.cluster_id, dynamic = w.dynamic,
                    geom = CASE WHEN w.surface IS NOT NULL THEN indoor.grid_center(d.origin_x, d.origin_y, d.origin_z, d.voxel_size, d.srid, v.i, v.j, v.k) END
             FROM _il_walk w, indoor.dataset d WHERE d.id = $1 AND v.dataset_id = $1 AND (v.i, v.j, v.k) = (w.i, w.j, w.k)",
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
    // the floor space the nearest floor space beside it (both by SQL on the voxels):
    // a floor voxel of a space that is not itself a stair or slope (a stair's
    // cluster may hold a scrap of floor, which is no floor to lead to).
    tx.execute(
            "INSERT INTO indoor.stair_end (dataset_id, id, stair_space, floor_space, \"end\", geom, approach)
             SELECT $1, p.id,
               (SELECT v.space_id FROM indoor.voxel v WHERE v.dataset_id = $1 AND v.walkable AND v.space_id IS NOT NULL AND v.surface = p.surface
                  AND ST_DWithin(v.geom, p.geom, 1.5) ORDER BY ST_3DDistance(v.geom, p.geom) LIMIT 1),
               (SELECT v.space_id FROM indoor.voxel v WHERE v.dataset_id = $1 AND v.walkable AND v.space_id IS NOT NULL AND v.surface = 'floor'
                  AND ST_DWithin(v.geom, p.geom, 1.5) AND abs(ST_Z(v.geom) - ST_Z(p.geom)) < 0.3
                  AND NOT EXISTS (SELECT 1 FROM indoor.space s WHERE s.dataset_id = $1 AND s.id = v.space_id AND s.kind IN ('stair', 'slope'))
                  ORDER BY ST_3DDistance(v.geom, p.geom) LIMIT 1),
               p.\"end\", p.geom, p.approach
             FROM _il_stair_end p
             WHERE EXISTS (SELECT 1 FROM indoor.voxel v WHERE v.dataset_id = $1 AND v.walkable AND v.space_id IS NOT NULL AND v.surface = p.surface AND ST_DWithin(v.geom, p.geom, 1.5))
             ORDER BY p.id",
            &[&input.id],
        )
        .await.what("writing stair ends")?;
    Ok(())
}

/// Rows written between two calls of `check` in [`write_mat`].
pub const CHECK_EVERY: usize = 1 << 16;

/// The MAT's output into `mat_point` (the balls, ids from 0 in order), `mat_sheet`
/// and `wall_voxel` (the wall-sheet voxels `wall`), into the dataset's attached
/// (empty or just cleared) partitions ([`dataset::attach_new`], [`dataset::ensure_derived`]).
///
/// `check` runs before every [`CHECK_EVERY`]-th ball (the caller's
/// interrupt check); its error ends the write.
pub async fn write_mat<E: From<DbError>>(
    tx: &Transaction<'_>,
    input: &ExtractionInput,
    out: &MatOutput,
    wall: &[VoxelKey],
    mut check: impl FnMut() -> Result<(), E>,
) -> Result<(), E> {
    let id = input.id;
    let (srid, grid) = (input.srid, &input.grid);
    let cols = ["dataset_id", "id", "geom", "radius", "theta", "nz", "sheet_id", "is_wall"];
    let mut w = CopyWriter::start(tx, &dataset::partition("mat_point", id), &cols).await.what("COPY into mat_point")?;
    for (n, b) in out.balls.iter().enumerate() {
        if n % CHECK_EVERY == 0 {
            check()?;
        }
        w.row(8);
        w.i32(id);
        w.i64(n as i64);
        w.point_z(srid, grid.to_world(b.centre));
        w.f32(b.radius as f32);
        w.f32(b.theta as f32);
        w.f32(b.nz() as f32);
        w.opt_i32(b.sheet.map(|s| s as i32));
        w.bool(b.is_wall);
        w.maybe_flush().await.what("COPY into mat_point")?;
    }
    w.finish().await.what("COPY into mat_point")?;
    let cols = ["dataset_id", "id", "n_points", "median_radius", "std_radius", "median_theta", "median_nz", "area_m2", "is_wall"];
    let mut w = CopyWriter::start(tx, "indoor.mat_sheet", &cols).await.what("COPY into mat_sheet")?;
    for s in &out.sheets {
        w.row(9);
        w.i32(id);
        w.i32(s.id as i32);
        w.i32(s.stats.n_points as i32);
        w.f32(s.stats.median_radius as f32);
        w.f32(s.stats.std_radius as f32);
        w.f32(s.stats.median_theta as f32);
        w.f32(s.stats.median_nz as f32);
        w.f32(s.stats.area_m2 as f32);
        w.bool(s.is_wall);
        w.maybe_flush().await.what("COPY into mat_sheet")?;
    }
    w.finish().await.what("COPY into mat_sheet")?;
    let cols = ["dataset_id", "i", "j", "k", "geom"];
    let mut w = CopyWriter::start(tx, &dataset::partition("wall_voxel", id), &cols).await.what("COPY into wall_voxel")?;
    for k in wall {
        w.row(5);
        w.i32(id);
        w.i32(k.0);
        w.i32(k.1);
        w.i32(k.2);
        w.point_z(srid, grid.center(*k));
        w.maybe_flush().await.what("COPY into wall_voxel")?;
    }
    w.finish().await.what("COPY into wall_voxel")?;
    Ok(())
}

/// The navigation graph into `indoor.node` and `indoor.edge` (`graph = 'navigation'`),
/// each edge's cost and reverse cost its line's length.
pub async fn write_navigation(tx: &Transaction<'_>, input: &ExtractionInput, g: &NavGraph) -> Result<(), DbError> {
    let id = input.id;
    let cols = ["dataset_id", "id", "graph", "kind", "space_id", "door_id", "geom"];
    let mut w = CopyWriter::start(tx, "indoor.node", &cols).await.what("COPY navigation nodes")?;
    for n in &g.nodes {
        w.row(7);
        w.i32(id);
        w.i32(n.id);
        w.text("navigation");
        w.text(n.kind.as_str());
        w.opt_i32(n.space);
        w.opt_i32(n.door);
        w.point_z(input.srid, n.at);
        w.maybe_flush().await.what("COPY navigation nodes")?;
    }
    w.finish().await.what("COPY navigation nodes")?;
    let cols = ["dataset_id", "id", "graph", "source", "target", "cost", "reverse_cost", "wheelchair", "geom"];
    let mut w = CopyWriter::start(tx, "indoor.edge", &cols).await.what("COPY navigation edges")?;
    let mut geom = Vec::new();
    for e in &g.edges {
        let len = crate::model::polyline_length(&e.line);
        w.row(9);
        w.i32(id);
        w.i32(e.id);
        w.text("navigation");
        w.i32(e.source);
        w.i32(e.target);
        w.f64(len);
        w.f64(len);
        w.bool(e.wheelchair);
        geom.clear();
        ewkb::linestring_z(&mut geom, input.srid, &e.line);
        w.geom(&geom);
        w.maybe_flush().await.what("COPY navigation edges")?;
    }
    w.finish().await.what("COPY navigation edges")?;
    Ok(())
}

/// A row of `indoor.space`.
#[derive(Debug, Clone)]
pub struct SpaceRow {
    /// The space (its kind's class is written beside the kind).
    pub space: SpaceOut,
    /// Clear height, m.
    pub height_m: f64,
    /// Floor area, m².
    pub area_m2: f64,
    /// Walkable voxels of its cluster.
    pub n_voxels: usize,
}

/// The spaces into `indoor.space` (floor polygon and node at the floor's
/// height), then every walkable voxel's `space_id`: its cluster's space
/// (§4.3.1: a space is a merged cluster).
pub async fn write_spaces(tx: &Transaction<'_>, input: &ExtractionInput, rows: &[SpaceRow]) -> Result<(), DbError> {
    let cols = ["dataset_id", "id", "kind", "class", "floor_z", "height_m", "area_m2", "n_voxels", "geom", "node_geom"];
    let mut w = CopyWriter::start(tx, "indoor.space", &cols).await.what("COPY into space")?;
    let mut g = Vec::new();
    for r in rows {
        let s = &r.space;
        let rings: Vec<Vec<Vec<[f64; 3]>>> = s
            .polygon
            .0
            .iter()
            .map(|p| std::iter::once(p.exterior()).chain(p.interiors()).map(|r| r.0.iter().map(|c| [c.x, c.y, s.floor_z]).collect()).collect())
            .collect();
        g.clear();
        ewkb::multipolygon_z(&mut g, input.srid, &rings);
        w.row(10);
        w.i32(input.id);
        w.i32(s.id);
        w.text(s.kind.as_str());
        w.text(s.kind.class());
        w.f64(s.floor_z);
        w.f64(r.height_m);
        w.f64(r.area_m2);
        w.i32(r.n_voxels as i32);
        w.geom(&g);
        w.point_z(input.srid, [s.node[0], s.node[1], s.floor_z]);
        w.maybe_flush().await.what("COPY into space")?;
    }
    w.finish().await.what("COPY into space")?;
    tx.execute(
        "UPDATE indoor.voxel v SET space_id = v.cluster_id FROM indoor.space s
             WHERE v.dataset_id = $1 AND s.dataset_id = $1 AND s.id = v.cluster_id",
        &[&input.id],
    )
    .await
    .what("setting voxel.space_id")?;
    Ok(())
}
