//! One source of defaults (issue 11): the `DEFAULT` of every SQL extraction
//! function parameter that mirrors a pipeline parameter equals the value the
//! pipeline passes (`Config::default().sql_defaults()`), so an analyst's
//! by-hand call finds the same doors as `ingest`.

use crate::common;
use common::*;

#[test]
fn sql_function_defaults_are_the_pipeline_defaults() {
    let db = ScratchDb::new("sqldefaults");
    assert!(run(&db.url, &["datasets", "list"]).status.success());
    let wanted = indoorload::config::Config::default().sql_defaults();
    assert!(wanted.len() >= 9);
    for w in &wanted {
        let args = db.scalar(&format!(
            "SELECT pg_get_function_arguments(p.oid) FROM pg_proc p WHERE p.oid::regproc::text = '{}'",
            w.function
        ));
        // e.g. "ds integer, above_min double precision DEFAULT 0.3, …"
        let arg = args
            .split(", ")
            .find(|a| a.split_whitespace().next() == Some(w.parameter))
            .unwrap_or_else(|| panic!("{}: no parameter {} in ({args})", w.function, w.parameter));
        let default = arg.split(" DEFAULT ").nth(1).unwrap_or_else(|| panic!("{}({}) has no DEFAULT", w.function, w.parameter));
        let v: f64 = default.trim_end_matches("::double precision").trim().parse().unwrap_or_else(|_| panic!("{arg}"));
        assert!(
            (v - w.value).abs() < 1e-9,
            "{}({} DEFAULT {v}) differs from the pipeline's {} = {}: change the DEFAULT in the stage's file of sql/ (12_doors.sql, 15_spaces.sql, 16_graph.sql)",
            w.function,
            w.parameter,
            w.from,
            w.value
        );
    }
}
