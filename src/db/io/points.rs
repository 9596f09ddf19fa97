//! The raw cloud in the database: pgpointcloud patches in
//! `indoor.point_patch` (one row per patch, [`crate::db::codec::pcpatch`]), their
//! formats in `pointcloud_formats`, and the view `indoor.point` that explodes
//! them into the contract's one row per point (`sql/33_points.sql`).

use futures_util::{TryStreamExt, pin_mut};
use std::collections::HashMap;
use tokio_postgres::GenericClient;

use crate::db::codec::pcpatch::{self, PatchFormat};
use crate::db::{DbError, QueryContext};

/// The pcid of `format` with `srid` (registered on first use; a format
/// identical to an earlier dataset's is shared).
pub async fn register_format<C: GenericClient>(client: &C, srid: i32, format: &PatchFormat) -> Result<u32, DbError> {
    let pcid: i32 = client
        .query_one("SELECT indoor.point_format($1, $2)", &[&srid, &format.schema_xml()])
        .await
        .what("registering the point format")?
        .get(0);
    Ok(pcid as u32)
}

/// Every format in `pointcloud_formats` that parses as one of ours.
async fn formats<C: GenericClient>(client: &C) -> Result<HashMap<u32, PatchFormat>, DbError> {
    Ok(client
        .query("SELECT pcid, schema FROM pointcloud_formats", &[])
        .await
        .what("reading point formats")?
        .iter()
        .filter_map(|r| {
            let xml: Option<String> = r.get(1);
            PatchFormat::from_schema_xml(&xml?).ok().map(|f| (r.get::<_, i32>(0) as u32, f))
        })
        .collect())
}

/// Stream every point of dataset `id` to `f` (world x, y, z), patch by patch.
/// Returns the number of points.
pub async fn for_each_point<C: GenericClient>(client: &C, id: i32, mut f: impl FnMut([f64; 3])) -> Result<u64, DbError> {
    let formats = formats(client).await?;
    let stream = client
        .query_raw("SELECT pa::text FROM indoor.point_patch WHERE dataset_id = $1", [&id])
        .await
        .what("reading point patches")?;
    pin_mut!(stream);
    let mut wkb = Vec::new();
    let mut n = 0u64;
    while let Some(r) = stream.try_next().await.what("reading point patches")? {
        let hex: &str = r.get(0);
        let bad = |e: pcpatch::PatchError| DbError::Patch { dataset: id, message: e.to_string() };
        pcpatch::parse_hex(hex.as_bytes(), &mut wkb).map_err(bad)?;
        let (pcid, c) = pcpatch::decode(&wkb).map_err(bad)?;
        let fmt = formats.get(&pcid).ok_or_else(|| DbError::Patch { dataset: id, message: format!("pcid {pcid} is not a format indoorload reads") })?;
        for i in 0..c.len() {
            f(fmt.world(c.xyz(i)));
        }
        n += c.len() as u64;
    }
    Ok(n)
}
