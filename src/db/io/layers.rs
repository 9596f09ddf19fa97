//! QGIS layers of a dataset: the views of schema `ds_<name>` and their default
//! styles (sql/30_layers.sql, sql/31_styles.sql; FINDINGS "QGIS 3.22").
//!
//! # Examples
//! ```no_run
//! # async fn f(client: &tokio_postgres::Client) -> Result<(), indoorload::db::DbError> {
//! indoorload::db::layers::publish_layers(client, 7).await?;
//! // QGIS: schema ds_<name>, key column `id`, default styles from public.layer_styles.
//! # Ok(()) }
//! ```

use tokio_postgres::GenericClient;

use crate::db::{DbError, QueryContext};

/// Publish dataset `dataset_id` for QGIS: (re)create its layer schema with
/// `indoor.publish_layers` and write every layer's default style with
/// `indoor.publish_styles`. One statement, so both happen or neither (also
/// inside a caller's transaction).
pub async fn publish_layers<C: GenericClient>(client: &C, dataset_id: i32) -> Result<(), DbError> {
    // FROM runs first: the views exist before their styles are written.
    client
        .query_one("SELECT s, indoor.publish_styles($1) FROM indoor.publish_layers($1) s", &[&dataset_id])
        .await
        .what("publishing the QGIS layers and styles")?;
    Ok(())
}

/// Drop the layer schema of dataset `dataset_id` and its styles (`indoor.drop_layers`).
pub async fn drop_layers<C: GenericClient>(client: &C, dataset_id: i32) -> Result<(), DbError> {
    client.execute("SELECT indoor.drop_layers($1)", &[&dataset_id]).await.what("dropping the QGIS layers")?;
    Ok(())
}
