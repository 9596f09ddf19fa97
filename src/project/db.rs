//! Glue of the QGIS project: what [`super::qgs`] needs read from the
//! database (storeys, CRS, default styles, extent), the `.qgz` written into
//! `public.qgis_projects` (migrations/V13__qgis_projects.sql) under the dataset's name.
//! `indoor.drop_layers` (run when a dataset is dropped or republished)
//! deletes it.

use tokio_postgres::GenericClient;

use super::{Connection, Crs, ProjectSpec, qgz};
use crate::db::{DbError, QueryContext};

/// Everything the project of dataset `dataset_id` shows, read from the
/// database (its layers and styles must be published).
pub async fn spec<C: GenericClient>(client: &C, dataset_id: i32, connection: &Connection) -> Result<ProjectSpec, DbError> {
    // The dataset, its layer schema and its CRS.
    let r = client
        .query_one(
            "SELECT d.name, indoor._il_layer_schema(d.name), d.srid, coalesce(r.auth_name || ':' || r.auth_srid, 'EPSG:' || d.srid),
                    coalesce(r.srtext, ''), coalesce(r.proj4text, ''),
                    coalesce(substring(r.srtext from '^[A-Z_]+\\[\"([^\"]*)\"'), '')
             FROM indoor.dataset d LEFT JOIN spatial_ref_sys r ON r.srid = d.srid WHERE d.id = $1",
            &[&dataset_id],
        )
        .await
        .what("reading the dataset for its QGIS project")?;
    let (dataset, schema): (String, String) = (r.get(0), r.get(1));
    let crs = Crs { srid: r.get(2), authid: r.get(3), wkt: r.get(4), proj4: r.get(5), description: r.get(6) };
    let storeys = crate::db::io::storeys::read(client, dataset_id).await?;
    // The default style of each view (indoor.publish_styles).
    let styles = client
        .query(
            "SELECT f_table_name::text, styleqml::text FROM public.layer_styles
             WHERE f_table_catalog = current_database() AND f_table_schema = $1 AND useasdefault ORDER BY f_table_name",
            &[&schema],
        )
        .await
        .what("reading the default styles")?
        .iter()
        .map(|r| (r.get(0), r.get(1)))
        .collect();
    // Open on the spaces and nodes, with a 5 % margin.
    let e = client
        .query_one(
            "SELECT ST_XMin(b), ST_YMin(b), ST_XMax(b), ST_YMax(b) FROM (
               SELECT ST_Extent(g) AS b FROM (
                 SELECT geom AS g FROM indoor.space WHERE dataset_id = $1
                 UNION ALL SELECT geom FROM indoor.node WHERE dataset_id = $1) x) y",
            &[&dataset_id],
        )
        .await
        .what("the extent of the dataset")?;
    let extent = match (e.get::<_, Option<f64>>(0), e.get::<_, Option<f64>>(1), e.get::<_, Option<f64>>(2), e.get::<_, Option<f64>>(3)) {
        (Some(a), Some(b), Some(c), Some(d)) => {
            let m = 0.05 * (c - a).max(d - b).max(1.0);
            [a - m, b - m, c + m, d + m]
        }
        _ => [0.0, 0.0, 1.0, 1.0],
    };
    Ok(ProjectSpec { dataset, schema, connection: connection.clone(), crs, storeys, styles, extent })
}

/// Write (or replace) the QGIS project of dataset `dataset_id` into
/// `public.qgis_projects`; returns the size of the `.qgz` in bytes.
pub async fn store<C: GenericClient>(client: &C, dataset_id: i32, connection: &Connection) -> Result<usize, DbError> {
    let spec = spec(client, dataset_id, connection).await?;
    let bytes = qgz(&spec);
    // The row as QGIS writes it: metadata last_modified_time (UTC) and _user; ours says which dataset.
    client
        .execute(
            "INSERT INTO public.qgis_projects (name, metadata, content)
             VALUES ($1, jsonb_build_object('last_modified_time', (now() AT TIME ZONE 'utc')::text,
                                            'last_modified_user', current_user, 'indoorload_dataset', $1::text), $2)
             ON CONFLICT (name) DO UPDATE SET metadata = EXCLUDED.metadata, content = EXCLUDED.content",
            &[&spec.dataset, &bytes],
        )
        .await
        .what("storing the QGIS project in public.qgis_projects")?;
    Ok(bytes.len())
}
