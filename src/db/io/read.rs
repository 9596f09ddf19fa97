//! Reading a dataset back: the navigation model (for export, plot, route),
//! the extraction input (for `process`), and what later extraction stages
//! read of earlier ones (spaces, doors, stair ends).

use tokio_postgres::GenericClient;

use crate::db::codec::ewkb::Geometry;
use crate::db::{DbError, QueryContext};
use crate::grid::{Grid, VoxelKey};
use crate::model::Sample;
use crate::model::{Door, Edge, GraphKind, NavModel, Node, NodeKind, Polygon2, Space, SpaceKind};
use crate::model::SpaceOut;
use crate::subspace::graph::NavStairEnd;
use crate::voxel::{CentroidAccumulator, VoxelStat};

/// A dataset's grid and CRS.
#[derive(Debug, Clone, Copy)]
pub struct DatasetGrid {
    /// Id.
    pub id: i32,
    /// CRS.
    pub srid: i32,
    /// Grid.
    pub grid: Grid,
}

/// The grid of dataset `name` (published datasets only).
pub async fn grid<C: GenericClient>(c: &C, name: &str) -> Result<DatasetGrid, DbError> {
    let r = c
        .query_opt("SELECT id, srid, origin_x, origin_y, origin_z, voxel_size FROM indoor.dataset WHERE name = $1", &[&name])
        .await
        .what("finding the dataset")?
        .ok_or_else(|| DbError::NotFound { name: name.to_string() })?;
    Ok(DatasetGrid { id: r.get(0), srid: r.get(1), grid: Grid::new([r.get(2), r.get(3), r.get(4)], r.get(5)) })
}

fn rings(g: Geometry) -> Vec<Polygon2> {
    let open = |r: Vec<[f64; 3]>| -> Vec<[f64; 2]> {
        let mut v: Vec<[f64; 2]> = r.into_iter().map(|p| [p[0], p[1]]).collect();
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        v
    };
    let poly = |rs: Vec<Vec<[f64; 3]>>| {
        let mut it = rs.into_iter();
        Polygon2 { exterior: it.next().map(open).unwrap_or_default(), holes: it.map(open).collect() }
    };
    match g {
        Geometry::Polygon(p) => vec![poly(p)],
        Geometry::MultiPolygon(ps) => ps.into_iter().map(poly).collect(),
        _ => Vec::new(),
    }
}

/// A point column (EWKB); NaN when it cannot be read.
fn point(r: &tokio_postgres::Row, i: usize) -> [f64; 3] {
    match r.try_get(i) {
        Ok(Geometry::Point(p)) => p,
        _ => [f64::NAN; 3],
    }
}

/// A nullable geometry column (EWKB); `None` when NULL or unreadable.
fn geometry(r: &tokio_postgres::Row, i: usize) -> Option<Geometry> {
    r.try_get::<_, Option<Geometry>>(i).ok().flatten()
}

/// Everything `export`, `plot` and `route` need of dataset `name`.
pub async fn model<C: GenericClient>(c: &C, name: &str) -> Result<NavModel, DbError> {
    let d = grid(c, name).await?;
    let id = d.id;
    let mut spaces = Vec::new();
    for r in c
        .query(
            "SELECT id, kind, floor_z, coalesce(height_m, 0), coalesce(area_m2, 0), ST_AsEWKB(geom), class FROM indoor.space WHERE dataset_id = $1 ORDER BY id",
            &[&id],
        )
        .await
        .what("reading spaces")?
    {
        let g = geometry(&r, 5);
        let kind = SpaceKind::parse(r.get(1)).unwrap_or(SpaceKind::Room);
        spaces.push(Space {
            id: r.get::<_, i32>(0) as i64,
            kind,
            transit: r.get::<_, Option<&str>>(6) == Some("TransitionSpace") && kind.class() != "TransitionSpace",
            floor_z: r.get(2),
            height_m: r.get(3),
            area_m2: r.get(4),
            polygons: g.map(rings).unwrap_or_default(),
        });
    }
    let doors = doors(c, id).await?;
    let mut nodes = Vec::new();
    for r in c
        .query("SELECT id, graph, kind, space_id, door_id, ST_AsEWKB(geom) FROM indoor.node WHERE dataset_id = $1 ORDER BY graph, id", &[&id])
        .await
        .what("reading nodes")?
    {
        nodes.push(Node {
            id: r.get::<_, i32>(0) as i64,
            graph: GraphKind::parse(r.get(1)).unwrap_or(GraphKind::Navigation),
            kind: NodeKind::parse(r.get(2)).unwrap_or(NodeKind::Subspace),
            space_id: r.get::<_, Option<i32>>(3).map(i64::from),
            door_id: r.get::<_, Option<i32>>(4).map(i64::from),
            pos: point(&r, 5),
        });
    }
    let mut edges = Vec::new();
    for r in c
        .query(
            "SELECT id, graph, source, target, cost, reverse_cost, wheelchair, ST_AsEWKB(geom) FROM indoor.edge WHERE dataset_id = $1 ORDER BY graph, id",
            &[&id],
        )
        .await
        .what("reading edges")?
    {
        let line = match geometry(&r, 7) {
            Some(Geometry::LineString(l)) => l,
            _ => Vec::new(),
        };
        edges.push(Edge {
            id: r.get::<_, i32>(0) as i64,
            graph: GraphKind::parse(r.get(1)).unwrap_or(GraphKind::Navigation),
            source: r.get::<_, i32>(2) as i64,
            target: r.get::<_, i32>(3) as i64,
            cost: r.get(4),
            reverse_cost: r.get(5),
            wheelchair: r.get(6),
            line,
        });
    }
    Ok(NavModel { dataset: name.to_string(), srid: d.srid, spaces, doors, nodes, edges })
}

/// What the extraction ([`crate::pipeline::run`]) works on: a loaded dataset.
#[derive(Debug, Clone)]
pub struct ExtractionInput {
    /// Dataset id.
    pub id: i32,
    /// CRS.
    pub srid: i32,
    /// The dataset's grid.
    pub grid: Grid,
    /// Occupied voxels with their stats.
    pub voxels: Vec<(crate::grid::VoxelKey, VoxelStat)>,
    /// Trajectory (world coordinates).
    pub trajectory: Vec<Sample>,
    /// Thinned cloud, local coordinates (relative to the grid origin): one
    /// centroid per occupied cube of `thin_cell`; empty when the MAT is not rerun.
    pub thinned: Vec<[f64; 3]>,
    /// Edge of the cubes `thinned` was thinned to, m ([`crate::mat::MatParams::thin_cell`]; 0 when it is empty).
    pub thin_cell: f64,
}

/// Voxels, trajectory and (when `thin_to` is given) the thinned cloud of dataset `id`, streamed.
pub async fn extraction_input(
    c: &tokio_postgres::Client,
    d: DatasetGrid,
    thin_to: Option<f64>,
) -> Result<ExtractionInput, DbError> {
    let id = d.id;
    let voxels = c
        .query("SELECT i, j, k, n_points, t_first, t_last FROM indoor.voxel WHERE dataset_id = $1", &[&id])
        .await
        .what("reading voxels")?
        .iter()
        .map(|r| {
            let stat = VoxelStat {
                n_points: r.get::<_, i32>(3) as u32,
                t_first: r.get::<_, Option<f64>>(4).unwrap_or(f64::NAN),
                t_last: r.get::<_, Option<f64>>(5).unwrap_or(f64::NAN),
            };
            ((r.get(0), r.get(1), r.get(2)), stat)
        })
        .collect();
    let trajectory = c
        .query("SELECT t, ST_X(geom), ST_Y(geom), ST_Z(geom) FROM indoor.trajectory WHERE dataset_id = $1 ORDER BY seq", &[&id])
        .await
        .what("reading the trajectory")?
        .iter()
        .map(|r| Sample { t: r.get(0), p: [r.get(1), r.get(2), r.get(3)] })
        .collect();
    let mut thinned = Vec::new();
    if let Some(s) = thin_to {
        let mut acc = CentroidAccumulator::new(Grid::new(d.grid.origin, s));
        super::points::for_each_point(c, id, |p| acc.add(p)).await?;
        thinned = acc.finish_local();
    }
    Ok(ExtractionInput { id, srid: d.srid, grid: d.grid, voxels, trajectory, thinned, thin_cell: thin_to.unwrap_or(0.0) })
}

/// Walkable voxel centres of dataset `id` (world) with their space.
pub async fn walkable_voxels<C: GenericClient>(c: &C, id: i32) -> Result<Vec<([f64; 3], Option<i32>)>, DbError> {
    let rows = c
        .query("SELECT ST_X(geom), ST_Y(geom), ST_Z(geom), space_id FROM indoor.voxel WHERE dataset_id = $1 AND walkable", &[&id])
        .await
        .what("reading walkable voxels")?;
    Ok(rows.iter().map(|r| ([r.get(0), r.get(1), r.get(2)], r.get(3))).collect())
}

/// Wall-sheet voxel centres of dataset `id` (world).
pub async fn wall_voxel_centres<C: GenericClient>(c: &C, id: i32) -> Result<Vec<[f64; 3]>, DbError> {
    let rows = c
        .query("SELECT ST_X(geom), ST_Y(geom), ST_Z(geom) FROM indoor.wall_voxel WHERE dataset_id = $1", &[&id])
        .await
        .what("reading wall voxels")?;
    Ok(rows.iter().map(|r| [r.get(0), r.get(1), r.get(2)]).collect())
}

/// The spaces of dataset `id` as the stages after `spaces` need them, read
/// back by id (the order they were built in); a space whose polygon cannot
/// be read has an empty one.
pub async fn extraction_spaces<C: GenericClient>(c: &C, id: i32) -> Result<Vec<SpaceOut>, DbError> {
    let rows = c
        .query("SELECT id, kind, floor_z, ST_AsEWKB(geom), ST_X(node_geom), ST_Y(node_geom) FROM indoor.space WHERE dataset_id = $1 ORDER BY id", &[&id])
        .await
        .what("reading spaces")?;
    let ring = |r: &Vec<[f64; 3]>| geo::LineString::from(r.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>());
    let polygon = |rings: &Vec<Vec<[f64; 3]>>| {
        geo::Polygon::new(rings.first().map(ring).unwrap_or_else(|| geo::LineString::new(vec![])), rings.iter().skip(1).map(ring).collect())
    };
    let mut out = Vec::with_capacity(rows.len());
    for r in &rows {
        let kind = SpaceKind::parse(r.get(1)).unwrap_or(SpaceKind::Room);
        let polygon = match geometry(r, 3) {
            Some(Geometry::MultiPolygon(ps)) => geo::MultiPolygon(ps.iter().map(polygon).collect()),
            Some(Geometry::Polygon(p)) => geo::MultiPolygon(vec![polygon(&p)]),
            _ => geo::MultiPolygon(vec![]),
        };
        out.push(SpaceOut { id: r.get(0), kind, floor_z: r.get(2), polygon, node: [r.get(4), r.get(5)] });
    }
    Ok(out)
}

/// The doors of dataset `id` (`indoor.door`), by id; a centre that cannot
/// be read is NaN.
pub async fn doors<C: GenericClient>(c: &C, id: i32) -> Result<Vec<Door>, DbError> {
    read_doors(c, id, "ORDER BY id").await
}

/// The doors of dataset `id` in the table's order (no `ORDER BY`; the
/// spaces stage's partition depends on it), else as [`doors`].
pub async fn doors_in_table_order<C: GenericClient>(c: &C, id: i32) -> Result<Vec<Door>, DbError> {
    read_doors(c, id, "").await
}

/// The one reader of `indoor.door` rows; `order` ends the query.
async fn read_doors<C: GenericClient>(c: &C, id: i32, order: &str) -> Result<Vec<Door>, DbError> {
    let rows = c
        .query(
            &format!("SELECT id, ST_AsEWKB(geom), width_m, height_m, method, space_a, space_b, normal_x, normal_y FROM indoor.door WHERE dataset_id = $1 {order}"),
            &[&id],
        )
        .await
        .what("reading doors")?;
    Ok(rows
        .iter()
        .map(|r| {
            let nx: Option<f64> = r.get(7);
            let ny: Option<f64> = r.get(8);
            Door {
                id: r.get::<_, i32>(0) as i64,
                center: point(r, 1),
                width_m: r.get(2),
                height_m: r.get(3),
                method: r.get(4),
                space_a: r.get::<_, Option<i32>>(5).map(i64::from),
                space_b: r.get::<_, Option<i32>>(6).map(i64::from),
                normal: nx.zip(ny).map(|(x, y)| [x, y]),
            }
        })
        .collect())
}

/// The stair ends of dataset `id` as the navigation graph needs them, by id.
pub async fn navigation_stair_ends<C: GenericClient>(c: &C, id: i32) -> Result<Vec<NavStairEnd>, DbError> {
    let rows = c
        .query(
            "SELECT id, ST_X(geom), ST_Y(geom), ST_Z(geom), stair_space, floor_space, \"end\",
                    ST_X(approach), ST_Y(approach), ST_Z(approach) FROM indoor.stair_end WHERE dataset_id = $1 ORDER BY id",
            &[&id],
        )
        .await
        .what("reading stair ends")?;
    Ok(rows
        .iter()
        .map(|r| NavStairEnd {
            id: r.get(0),
            at: [r.get(1), r.get(2), r.get(3)],
            stair_space: r.get(4),
            floor_space: r.get(5),
            top: r.get::<_, &str>(6) == "top",
            approach: match (r.get::<_, Option<f64>>(7), r.get::<_, Option<f64>>(8), r.get::<_, Option<f64>>(9)) {
                (Some(x), Some(y), Some(z)) => Some([x, y, z]),
                _ => None,
            },
        })
        .collect())
}

/// The wall-sheet voxels of dataset `id` (`indoor.wall_voxel`), for the stages after `mat` when it is not rerun.
pub async fn wall_voxel_keys<C: GenericClient>(c: &C, id: i32) -> Result<Vec<VoxelKey>, DbError> {
    let rows = c.query("SELECT i, j, k FROM indoor.wall_voxel WHERE dataset_id = $1", &[&id]).await.what("reading wall voxels")?;
    Ok(rows.iter().map(|r| (r.get(0), r.get(1), r.get(2))).collect())
}

/// Keys of the voxels of dataset `id` whose boolean column `flag` of
/// `indoor.voxel` is set: `in_door` (marked by `indoor.mark_door_voxels`),
/// `dynamic` (the walkable stage's moving objects). `flag` is one of those
/// column names, never user input.
pub async fn flagged_voxel_keys<C: GenericClient>(c: &C, id: i32, flag: &'static str) -> Result<Vec<VoxelKey>, DbError> {
    let rows = c
        .query(&format!("SELECT i, j, k FROM indoor.voxel WHERE dataset_id = $1 AND {flag}"), &[&id])
        .await
        .what(&format!("reading {flag} voxels"))?;
    Ok(rows.iter().map(|r| (r.get(0), r.get(1), r.get(2))).collect())
}

/// Rows of dataset `id` in table `indoor.<table>`.
pub async fn count_rows<C: GenericClient>(c: &C, table: &str, id: i32) -> Result<usize, DbError> {
    let n: i64 = c
        .query_one(&format!("SELECT count(*) FROM indoor.{table} WHERE dataset_id = $1"), &[&id])
        .await
        .what(&format!("counting {table}"))?
        .get(0);
    Ok(n as usize)
}

/// The door-candidate voxels of dataset `id` and how each was found
/// (`indoor.door_candidates`, thesis §4.2.2: the walk under a wall sheet, or
/// between sheets around it).
pub async fn door_candidates<C: GenericClient>(
    c: &C,
    id: i32,
    p: &crate::doors::DoorParams,
) -> Result<std::collections::HashMap<VoxelKey, crate::doors::Method>, DbError> {
    let rows = c
        .query(
            "SELECT i, j, k, method FROM indoor.door_candidates($1, $2, $3, $4, $5)",
            &[&id, &p.above.min, &p.above.max, &p.around_radius, &p.sectors],
        )
        .await
        .what("indoor.door_candidates")?;
    Ok(rows.iter().filter_map(|r| crate::doors::Method::parse(r.get::<_, &str>(3)).map(|m| ((r.get(0), r.get(1), r.get(2)), m))).collect())
}

/// The doors of dataset `id` whose two sides are one space (`space_a = space_b`), by id.
pub async fn self_joining_doors<C: GenericClient>(c: &C, id: i32) -> Result<Vec<i32>, DbError> {
    let rows = c
        .query("SELECT id FROM indoor.door WHERE dataset_id = $1 AND space_a = space_b ORDER BY id", &[&id])
        .await
        .what("checking doors for leaks")?;
    Ok(rows.iter().map(|r| r.get(0)).collect())
}

/// A walkable voxel of a merged cluster (`indoor.voxel` with a `cluster_id`).
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterVoxel {
    /// Its merged cluster.
    pub cluster: i32,
    /// The voxel.
    pub key: VoxelKey,
    /// `floor`, `stair` or `slope`, when set.
    pub surface: Option<String>,
}

/// The merged clusters' voxels of dataset `id`, in the table's order.
pub async fn cluster_voxels<C: GenericClient>(c: &C, id: i32) -> Result<Vec<ClusterVoxel>, DbError> {
    let rows = c
        .query("SELECT cluster_id, i, j, k, surface FROM indoor.voxel WHERE dataset_id = $1 AND cluster_id IS NOT NULL", &[&id])
        .await
        .what("reading clusters")?;
    Ok(rows.iter().map(|r| ClusterVoxel { cluster: r.get(0), key: (r.get(1), r.get(2), r.get(3)), surface: r.get(4) }).collect())
}
