//! A test that cannot run fails in CI (issue 11): `common::skip` panics under
//! `CI=true` and otherwise prints `SKIPPED` and records the reason for
//! scripts/test.sh's count. Checked by running this test binary's probe twice.

use crate::common;

use std::process::Command;

#[test]
fn probe_skip() {
    if std::env::var("INDOORLOAD_SKIP_PROBE").is_err() {
        return;
    }
    common::skip("probe", "a probe of the skip rule");
}

#[test]
fn a_test_that_cannot_run_fails_in_ci_and_is_counted_locally() {
    let exe = std::env::current_exe().unwrap();
    let file = common::temp_dir("skips").join("skips.txt");
    let probe = |ci: Option<&str>| {
        let mut c = Command::new(&exe);
        c.args(["--exact", "skips::probe_skip", "--test-threads=1", "--nocapture"]).env("INDOORLOAD_SKIP_PROBE", "1").env("INDOORLOAD_SKIP_FILE", &file);
        match ci {
            Some(v) => c.env("CI", v),
            None => c.env_remove("CI"),
        };
        c.output().unwrap()
    };
    let out = probe(Some("true"));
    assert!(!out.status.success(), "CI=true: a skip is a failure");
    assert!(String::from_utf8_lossy(&out.stdout).contains("cannot run in CI: a probe of the skip rule") || String::from_utf8_lossy(&out.stderr).contains("cannot run in CI"));
    assert!(!file.exists(), "not counted as a skip in CI");
    let out = probe(None);
    assert!(out.status.success(), "locally a skip passes: {}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("SKIPPED probe: a probe of the skip rule"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "probe: a probe of the skip rule\n", "recorded for scripts/test.sh");
}
