//! The functions and views of `sql/`: installed after the migrations, and
//! again whenever their text changes.
//!
//! # Why
//! A refinery migration is frozen once a database has applied it (its
//! checksum is stored). Tables change by new migrations (`migrations/`,
//! fix forward); functions and views are code that every build brings with
//! it, so they are not migrations: [`install`] compares the hash of each file
//! of [`ROUTINES`] with `indoor.sql_version` (migration V6) and, when any
//! differs, reinstalls the whole set in one transaction.
//!
//! # How
//! 1. Note the datasets whose QGIS layer schema `ds_<name>` exists and drop
//!    those schemas (their views may use what is about to be replaced).
//! 2. Drop every function, procedure and view of schema `indoor` that no
//!    extension owns (`DROP … RESTRICT`: an object of a user that depends on
//!    them stops the upgrade with the server's list of dependents instead of
//!    being dropped silently).
//! 3. Run the files in order, re-publish the noted layer schemas with the new
//!    `indoor.publish_layers`/`publish_styles`, record the hashes, commit.
//!
//! Readers never see a half-installed set; a command of another build that
//! runs a function at that moment fails and leaves nothing (like any failed
//! load). The caller holds the migration advisory lock.

use tokio_postgres::Client;

use crate::db::{DbError, QueryContext};

macro_rules! sql_file {
    ($f:literal) => {
        ($f, include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/", $f)))
    };
}

/// The function/view files of `sql/`, in installation order (file name, text).
pub const ROUTINES: &[(&str, &str)] = &[
    // The voxel grid's helpers first: the stages' SQL functions call them.
    sql_file!("02_voxels.sql"),
    // One file per pipeline stage with SQL, in run order (10 + the stage's place in `Stage::ALL`).
    sql_file!("12_doors.sql"),
    sql_file!("14_leaks.sql"),
    sql_file!("15_spaces.sql"),
    sql_file!("16_graph.sql"),
    sql_file!("17_subspace.sql"),
    // Layers, styles, the analysts' API, the points, the storeys.
    sql_file!("30_layers.sql"),
    sql_file!("31_styles.sql"),
    sql_file!("32_api.sql"),
    sql_file!("33_points.sql"),
    sql_file!("34_storeys.sql"),
];

/// FNV-1a (64 bit) of `text`, as 16 hex digits: a stable fingerprint of a file
/// (not a security measure; the files come with the binary).
pub fn fingerprint(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// What [`install`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Installed {
    /// Files whose text differed from the installed one (empty: nothing to do).
    pub changed: Vec<String>,
    /// Datasets whose layer schema was re-published.
    pub republished: Vec<i32>,
}

/// Install the functions and views of this build when the database holds
/// other ones (a no-op costing one query when it holds these).
pub async fn install(client: &mut Client) -> Result<Installed, DbError> {
    let rows = client.query("SELECT file, hash FROM indoor.sql_version", &[]).await.what("reading indoor.sql_version")?;
    let have: std::collections::HashMap<String, String> = rows.iter().map(|r| (r.get(0), r.get(1))).collect();
    let changed: Vec<String> = ROUTINES
        .iter()
        .filter(|(f, text)| have.get(*f).map(String::as_str) != Some(fingerprint(text).as_str()))
        .map(|(f, _)| f.to_string())
        .collect();
    if changed.is_empty() && have.len() == ROUTINES.len() {
        return Ok(Installed::default());
    }
    let tx = client.transaction().await.what("begin")?;
    // 1. The published layer schemas, by the installed naming rule.
    let layered: Vec<i32> = tx
        .query(
            "SELECT id FROM indoor.dataset
             WHERE name IS NOT NULL AND to_regnamespace(indoor._il_layer_schema(name)) IS NOT NULL ORDER BY id",
            &[],
        )
        .await
        .what("finding the published layer schemas")?
        .iter()
        .map(|r| r.get(0))
        .collect();
    for id in &layered {
        crate::db::io::layers::drop_layers(&tx, *id).await?;
    }
    // 2. The old functions and views (not those of extensions installed into indoor).
    let not_extension = "NOT EXISTS (SELECT 1 FROM pg_depend d WHERE d.objid = o.oid AND d.classid = $1::text::regclass AND d.deptype = 'e')";
    let views: Vec<String> = tx
        .query(
            &format!("SELECT o.oid::regclass::text FROM pg_class o WHERE o.relnamespace = 'indoor'::regnamespace AND o.relkind IN ('v', 'm') AND {not_extension}"),
            &[&"pg_class"],
        )
        .await
        .what("listing the views of schema indoor")?
        .iter()
        .map(|r| r.get(0))
        .collect();
    let routines: Vec<String> = tx
        .query(
            &format!("SELECT o.oid::regprocedure::text FROM pg_proc o WHERE o.pronamespace = 'indoor'::regnamespace AND o.prokind IN ('f', 'p') AND {not_extension}"),
            &[&"pg_proc"],
        )
        .await
        .what("listing the functions of schema indoor")?
        .iter()
        .map(|r| r.get(0))
        .collect();
    for (kind, list) in [("VIEW", &views), ("ROUTINE", &routines)] {
        if list.is_empty() {
            continue;
        }
        // One statement: dependencies among the dropped objects are fine, others are not.
        if let Err(e) = tx.batch_execute(&format!("DROP {kind} {} RESTRICT", list.join(", "))).await {
            let detail = crate::db::pg_message(&e);
            return Err(DbError::Migrate {
                message: format!(
                    "cannot replace the SQL functions and views of schema indoor with this build's: {detail}. \
                     Objects made outside indoorload depend on them: drop those, run indoorload again, then recreate them"
                ),
            });
        }
    }
    // 3. This build's files, the layer schemas again, the hashes.
    for (file, text) in ROUTINES {
        tx.batch_execute(text).await.what(&format!("installing sql/{file}"))?;
    }
    for id in &layered {
        crate::db::io::layers::publish_layers(&tx, *id).await?;
    }
    tx.execute("DELETE FROM indoor.sql_version", &[]).await.what("recording the installed SQL")?;
    let by = format!("indoorload {}", env!("CARGO_PKG_VERSION"));
    for (file, text) in ROUTINES {
        tx.execute("INSERT INTO indoor.sql_version (file, hash, installed_by) VALUES ($1, $2, $3)", &[file, &fingerprint(text), &by])
            .await
            .what("recording the installed SQL")?;
    }
    tx.commit().await.what("commit of the SQL functions")?;
    tracing::info!("installed the SQL functions and views of this build ({}); re-published the layers of {} dataset(s)", changed.join(", "), layered.len());
    Ok(Installed { changed, republished: layered })
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn fingerprints_are_stable_and_sensitive() {
        // FNV-1a 64 reference values.
        assert_eq!(fingerprint(""), "cbf29ce484222325");
        assert_eq!(fingerprint("a"), "af63dc4c8601ec8c");
        assert_ne!(fingerprint(ROUTINES[0].1), fingerprint(&format!("{} ", ROUTINES[0].1)));
    }

    #[test]
    fn routine_files_make_no_tables() {
        // Tables belong in migrations; a routine file is run again on every change.
        for (file, text) in ROUTINES {
            for line in text.lines() {
                let l = line.trim_start().to_ascii_uppercase();
                let creates_indoor_table = (l.starts_with("CREATE TABLE") || l.starts_with("ALTER TABLE")) && l.contains("INDOOR.");
                assert!(!creates_indoor_table, "sql/{file}: {line}: table changes go into a new migration (migrations/README.md)");
            }
        }
    }

    /// A released migration's text never changes (refinery would refuse every
    /// database that applied it): add a new migration instead. Append a line
    /// here for each new migration once it is merged.
    #[test]
    fn released_migrations_are_frozen() {
        macro_rules! m {
            ($f:literal) => {
                ($f, include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/migrations/", $f)))
            };
        }
        let frozen = [
            (m!("V1__schema.sql"), "b766d7bfdd1ca06a"),
            (m!("V2__extraction.sql"), "b71a1041a82b4d9b"),
            (m!("V3__layers.sql"), "856adfa6b91fe24f"),
            (m!("V4__styles.sql"), "3300307baef25cf6"),
            (m!("V5__api.sql"), "b53bd095d87849b9"),
            (m!("V6__sql_version.sql"), "a9b718bc94dfa1a7"),
            (m!("V7__dataset_names.sql"), "12b133aa2ccdc637"),
            (m!("V10__point_patches.sql"), "a03e118a8f0783d9"),
            (m!("V12__storeys.sql"), "c48273ff6e880c75"),
            (m!("V13__qgis_projects.sql"), "3c550930b813f946"),
            (m!("V14__voxel_walkable_index.sql"), "6145d5fdc2c6bfc3"),
        ];
        for ((file, text), hash) in frozen {
            assert_eq!(fingerprint(text), hash, "migrations/{file} changed after its release: revert it and write a new migration");
        }
    }

    #[test]
    fn the_schema_file_is_migration_v1() {
        let v1 = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/migrations/V1__schema.sql"));
        let f = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/sql/01_schema.sql"));
        assert_eq!(v1, f, "sql/01_schema.sql is V1 kept for reading; change tables with a new migration instead");
    }
}
