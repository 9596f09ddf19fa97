//! `indoorload export --format gpkg`: the layers of the stored QGIS project
//! (every [`LAYERS`] entry on every storey, filtered as in the project) copied
//! into one GeoPackage through GDAL's `ogr2ogr`, as layers
//! `storey<N>_<layer>` (`storey0_doors`, `storey1_navigation_edges` …), with
//! their default styles (and the door-width and space labels) in the
//! GeoPackage's `layer_styles` table, where QGIS looks for a GeoPackage
//! layer's default style (`f_table_schema` empty, `f_table_name` = the layer,
//! `useAsDefault`). For people who do not run PostGIS.

use std::path::Path;
use std::process::Command;

use super::{LAYERS, ProjectLayer, filter, label_expression, labeling_xml};
use crate::storeys::Storey;

/// A GeoPackage export that failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GpkgError {
    /// ogr2ogr is missing.
    #[error("ogr2ogr cannot be run ({0}); install GDAL (Debian: apt-get install gdal-bin, or scripts/setup-postgis.sh)")]
    NoOgr2ogr(String),
    /// ogr2ogr failed on one layer.
    #[error("ogr2ogr failed on layer {layer}: {message}")]
    Ogr2ogr {
        /// The GeoPackage layer.
        layer: String,
        /// What ogr2ogr said.
        message: String,
    },
    /// The dataset has no storeys (loaded with --load-only, or processed before storeys existed).
    #[error("dataset {0} has no storeys: run `indoorload process --dataset {0}` first")]
    NoStoreys(String),
    /// The database URL.
    #[error(transparent)]
    Db(#[from] crate::db::DbError),
}

/// The GeoPackage layer name of `layer` on storey `storey`.
pub fn layer_name(layer: &ProjectLayer, storey: i32) -> String {
    format!("storey{storey}_{}", layer.name)
}

/// The GDAL `PG:` connection string of a database URL (without its password:
/// that goes to ogr2ogr as `PGPASSWORD`).
fn pg_source(url: &str) -> Result<(String, Option<String>), GpkgError> {
    let c = super::Connection::from_url(url)?;
    let pw = crate::db::conninfo(url)?.password;
    let q = |v: &str| format!("'{}'", v.replace('\\', "\\\\").replace('\'', "\\'"));
    Ok((format!("PG:dbname={} host={} port={} user={}", q(&c.dbname), q(&c.host), c.port, q(&c.user)), pw))
}

fn sql_literal(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

fn ogr2ogr(args: &[String], password: Option<&str>, layer: &str) -> Result<(), GpkgError> {
    let mut cmd = Command::new("ogr2ogr");
    cmd.args(args);
    if let Some(p) = password {
        cmd.env("PGPASSWORD", p);
    }
    let out = cmd.output().map_err(|e| GpkgError::NoOgr2ogr(e.to_string()))?;
    if !out.status.success() {
        return Err(GpkgError::Ogr2ogr { layer: layer.into(), message: String::from_utf8_lossy(&out.stderr).trim().to_string() });
    }
    Ok(())
}

/// Write the GeoPackage `path` (replaced if it exists) of the dataset whose
/// layer schema is `schema`, with `storeys`, reading from the database at `url`.
///
/// # Returns
/// The GeoPackage layer names written (styles table not counted).
pub fn export(url: &str, schema: &str, dataset: &str, storeys: &[Storey], path: &Path) -> Result<Vec<String>, GpkgError> {
    if storeys.is_empty() {
        return Err(GpkgError::NoStoreys(dataset.into()));
    }
    let (pg, password) = pg_source(url)?;
    let out = path.to_string_lossy().to_string();
    let _ = std::fs::remove_file(path);
    let mut names = Vec::new();
    for s in storeys {
        for l in LAYERS {
            let name = layer_name(l, s.id);
            // The view's rows of this storey, as the project's layer shows them.
            let sql = format!("SELECT * FROM \"{schema}\".\"{}\" WHERE {}", l.view, filter(l, s.id));
            let mut args: Vec<String> = vec!["-f".into(), "GPKG".into()];
            if !names.is_empty() {
                args.push("-update".into());
            }
            // The geometry type of the view (ogr2ogr cannot tell it from a -sql layer, so an empty one would be "Unknown").
            args.extend([out.clone(), pg.clone(), "-sql".into(), sql, "-nln".into(), name.clone(), "-nlt".into(), l.wkb.to_uppercase()]);
            args.extend(["-lco".into(), "GEOMETRY_NAME=geom".into()]);
            ogr2ogr(&args, password.as_deref(), &name)?;
            names.push(name);
        }
    }
    // The styles: each layer's default QML from public.layer_styles, with the labels of the project spliced in.
    let mut rows = Vec::new();
    for s in storeys {
        for l in LAYERS {
            let qml = match label_expression(l) {
                Some(e) => format!(
                    "replace(replace(st.styleqml::text, '</qgis>', {} || '</qgis>'), '<qgis ', '<qgis labelsEnabled=\"1\" ')",
                    sql_literal(&labeling_xml(e, if l.geometry == "Polygon" { 1 } else { 0 }))
                ),
                None => "st.styleqml::text".into(),
            };
            rows.push(format!(
                "SELECT ''::text AS f_table_catalog, ''::text AS f_table_schema, {name}::text AS f_table_name, 'geom'::text AS f_geometry_column,
                        {name}::text AS \"styleName\", {qml} AS \"styleQML\", ''::text AS \"styleSLD\", true AS \"useAsDefault\",
                        st.description::text AS description, st.owner::text AS owner, ''::text AS ui, now()::timestamp AS update_time
                 FROM public.layer_styles st
                 WHERE st.f_table_catalog = current_database() AND st.f_table_schema = {schema} AND st.f_table_name = {view} AND st.useasdefault",
                name = sql_literal(&layer_name(l, s.id)),
                schema = sql_literal(schema),
                view = sql_literal(l.view),
            ));
        }
    }
    let sql = rows.join("\nUNION ALL\n");
    ogr2ogr(&["-f".into(), "GPKG".into(), "-update".into(), out, pg, "-sql".into(), sql, "-nln".into(), "layer_styles".into()], password.as_deref(), "layer_styles")?;
    Ok(names)
}
