//! Measure an IndoorGML document's meaning (issue 14) with the checks of
//! `tests/gml_checks`: overlapping cell pairs, surface edges < 1 mm,
//! collinear corners, self-loops, zero-length and out-of-cell Transitions,
//! doors without ConnectionBoundary, broken boundary dualities.
//!
//! `cargo run --release --example gml_check -- FILE.gml...` prints one line
//! per file and exits 1 when any file has a defect.
//!
//! `gml_check --sfcgal-sql FILE.gml | psql -qAt DATABASE` checks the solids
//! exactly in PostGIS with `postgis_sfcgal` (valid, closed shells of
//! positive volume) and prints `solids|defects`.

#[path = "../tests/gml_checks/mod.rs"]
mod gml_checks;

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [flag, file] = args.as_slice()
        && flag == "--sfcgal-sql"
    {
        match std::fs::read_to_string(file) {
            Ok(t) => print!("{}", gml_checks::sfcgal_sql(&t)),
            Err(e) => {
                eprintln!("{file}: {e}");
                return std::process::ExitCode::FAILURE;
            }
        }
        return std::process::ExitCode::SUCCESS;
    }
    let mut bad = false;
    for f in std::env::args().skip(1) {
        let text = match std::fs::read_to_string(&f) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{f}: {e}");
                bad = true;
                continue;
            }
        };
        let d = gml_checks::check(&text);
        let defects = d.overlapping.len()
            + d.short_edges.len()
            + d.collinear.len()
            + d.self_loops.len()
            + d.zero_length.len()
            + d.outside.len()
            + d.doors_without_boundary.len()
            + d.bad_duality.len();
        bad |= defects > 0;
        println!("{f}: {}", d.summary());
        if defects > 0 {
            println!("  overlapping={:?}\n  outside={:?}\n  doors_without_boundary={:?}\n  collinear={:?}", d.overlapping, d.outside, d.doors_without_boundary, d.collinear);
        }
    }
    if bad { std::process::ExitCode::FAILURE } else { std::process::ExitCode::SUCCESS }
}
