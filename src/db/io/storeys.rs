//! The storeys' table (`indoor.storey`): read back, and written with every
//! storey reference set by `indoor.assign_storeys` (sql/34_storeys.sql,
//! set-based). Deriving them is the storeys stage's ([`crate::storeys`],
//! glue in `crate::pipeline::storeys`).

use tokio_postgres::GenericClient;

use crate::db::{DbError, QueryContext};
use crate::storeys::Storey;

/// Replace the `indoor.storey` rows of dataset `dataset_id` by `storeys` and
/// set every storey reference (`indoor.assign_storeys`).
pub async fn write<C: GenericClient>(client: &C, dataset_id: i32, storeys: &[Storey]) -> Result<(), DbError> {
    // Earlier storeys of this dataset go.
    client.execute("DELETE FROM indoor.storey WHERE dataset_id = $1", &[&dataset_id]).await.what("clearing indoor.storey")?;
    // One row per storey (a handful: a loop of inserts is fine).
    for s in storeys {
        client
            .execute(
                "INSERT INTO indoor.storey (dataset_id, id, level, half_level, name, floor_z, ceiling_z, z_min, z_max, n_spaces)
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10)",
                &[&dataset_id, &s.id, &s.level, &s.half_level, &s.name, &s.floor_z, &s.ceiling_z, &s.z_min, &s.z_max, &(s.n_spaces as i32)],
            )
            .await
            .what("writing indoor.storey")?;
    }
    // The references, set-based in SQL.
    client.query_one("SELECT indoor.assign_storeys($1)", &[&dataset_id]).await.what("indoor.assign_storeys")?;
    Ok(())
}

/// The storeys of dataset `dataset_id`, lowest first (empty for a dataset
/// processed before storeys existed).
pub async fn read<C: GenericClient>(client: &C, dataset_id: i32) -> Result<Vec<Storey>, DbError> {
    let rows = client
        .query(
            "SELECT id, level, half_level, name, floor_z, ceiling_z, z_min, z_max, n_spaces FROM indoor.storey WHERE dataset_id = $1 ORDER BY id",
            &[&dataset_id],
        )
        .await
        .what("reading indoor.storey")?;
    Ok(rows
        .iter()
        .map(|r| Storey {
            id: r.get(0),
            level: r.get(1),
            half_level: r.get(2),
            name: r.get(3),
            floor_z: r.get(4),
            ceiling_z: r.get(5),
            z_min: r.get(6),
            z_max: r.get(7),
            n_spaces: r.get::<_, i32>(8) as usize,
        })
        .collect())
}
