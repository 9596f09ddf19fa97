//! What the stored QGIS project of a dataset must show, by SQL: per storey
//! group, every layer's feature count with the project's own filter
//! (`indoorload::project::filter`), as the JSON `tests/qgis/check_project.py`
//! checks against.
//!
//! `cargo run --release --example project_expect -- DATASET > expect.json` (DATABASE_URL).

use indoorload::project::{LAYERS, filter, group_name};

#[tokio::main(flavor = "current_thread")]
async fn main() -> anyhow::Result<()> {
    let dataset = std::env::args().nth(1).ok_or_else(|| anyhow::anyhow!("usage: project_expect DATASET"))?;
    let url = std::env::var("DATABASE_URL").unwrap_or_else(|_| indoorload::db::DEFAULT_URL.into());
    let client = indoorload::db::connect(&url).await?;
    println!("{}", expect_json(&client, &dataset).await?);
    Ok(())
}

/// The expectation document of `dataset`.
async fn expect_json(client: &tokio_postgres::Client, dataset: &str) -> anyhow::Result<serde_json::Value> {
    let d = indoorload::db::read::grid(client, dataset).await?;
    let schema: String = client.query_one("SELECT indoor._il_layer_schema($1)", &[&dataset]).await?.get(0);
    let storeys = indoorload::db::io::storeys::read(client, d.id).await?;
    let mut groups = serde_json::Map::new();
    for s in &storeys {
        let mut layers = serde_json::Map::new();
        for l in LAYERS {
            // The view and the filter are ours (constants and an integer), not user input.
            let q = format!("SELECT count(*) FROM \"{schema}\".\"{}\" WHERE {}", l.view, filter(l, s.id));
            let n: i64 = client.query_one(&q, &[]).await?.get(0);
            layers.insert(l.name.to_string(), n.into());
        }
        groups.insert(group_name(s), layers.into());
    }
    let order: Vec<String> = storeys.iter().map(group_name).collect();
    Ok(serde_json::json!({"srid": d.srid, "groups": groups, "order": order}))
}
