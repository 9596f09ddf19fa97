//! Connections as a DBA sets them up (issue 11): TLS by libpq's `sslmode`
//! against the local server (scripts/setup-postgis.sh gives it `ssl = on` and
//! a certificate for 127.0.0.1/localhost signed by a local CA), the `PG*`
//! environment, passwords never printed, per-session timeouts.

use crate::common;

use common::{ScratchDb, bin, server};
use std::process::Command;

/// The local CA of scripts/setup-postgis.sh (or `INDOORLOAD_TEST_SSLROOTCERT`).
fn root_cert() -> Option<String> {
    if let Ok(p) = std::env::var("INDOORLOAD_TEST_SSLROOTCERT") {
        return Some(p);
    }
    let dir = std::fs::read_dir("/etc/postgresql").ok()?;
    dir.filter_map(|e| e.ok())
        .map(|e| e.path().join("main/indoorload-tls/ca.crt"))
        .find(|p| p.exists())
        .map(|p| p.display().to_string())
}

fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap()
}

/// Connect through the library, return (ssl in use, lock_timeout, statement_timeout).
fn probe(url: &str) -> Result<(bool, String, String), String> {
    rt().block_on(async {
        let c = indoorload::db::connect(url).await.map_err(|e| e.to_string())?;
        let r = c
            .query_one(
                "SELECT (SELECT ssl FROM pg_stat_ssl WHERE pid = pg_backend_pid()), current_setting('lock_timeout'), current_setting('statement_timeout')",
                &[],
            )
            .await
            .map_err(|e| e.to_string())?;
        Ok((r.get(0), r.get(1), r.get(2)))
    })
}

#[test]
fn sslmodes_behave_like_libpq() {
    let Some(ca) = root_cert() else {
        return common::skip("tls", "no CA certificate of scripts/setup-postgis.sh (run it, or set INDOORLOAD_TEST_SSLROOTCERT)");
    };
    let base = format!("{}/postgres", server());
    let q = |extra: &str| format!("{base}?{extra}");
    assert!(!probe(&q("sslmode=disable")).unwrap().0, "disable: plaintext");
    assert!(probe(&base).unwrap().0, "prefer (the default) uses TLS when the server offers it");
    assert!(probe(&q("sslmode=prefer")).unwrap().0);
    assert!(probe(&q("sslmode=require")).unwrap().0, "require: TLS without checks");
    assert!(probe(&q(&format!("sslmode=verify-ca&sslrootcert={ca}"))).unwrap().0);
    assert!(probe(&q(&format!("sslmode=verify-full&sslrootcert={ca}"))).unwrap().0, "the certificate names 127.0.0.1");
    // key=value words, a host name the certificate names, connected by address.
    let words = format!("host=localhost hostaddr=127.0.0.1 port=5432 user=postgres dbname=postgres sslmode=verify-full sslrootcert={ca}");
    assert!(probe(&words).unwrap().0);

    // A host name the certificate does not carry: verify-ca passes, verify-full refuses.
    let other = format!("host=db.invalid hostaddr=127.0.0.1 user=postgres dbname=postgres sslrootcert={ca}");
    assert!(probe(&format!("{other} sslmode=verify-ca")).unwrap().0);
    let e = probe(&format!("{other} sslmode=verify-full")).unwrap_err();
    assert!(e.contains("cannot connect") && (e.contains("certificate") || e.contains("hostname") || e.contains("TLS")), "{e}");

    // Another CA: the chain does not verify (require + sslrootcert is verify-ca, as in libpq).
    let dir = common::temp_dir("tls");
    let wrong = dir.join("other-ca.crt");
    let st = Command::new("openssl")
        .args(["req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj", "/CN=other", "-keyout"])
        .arg(dir.join("other.key"))
        .arg("-out")
        .arg(&wrong)
        .output()
        .expect("openssl runs");
    assert!(st.status.success());
    for mode in ["verify-ca", "verify-full", "require"] {
        let e = probe(&q(&format!("sslmode={mode}&sslrootcert={}", wrong.display()))).unwrap_err();
        assert!(e.contains("certificate") || e.contains("TLS"), "{mode}: {e}");
    }
    // A missing root certificate is named.
    let e = probe(&q("sslmode=verify-full&sslrootcert=/nonexistent/ca.crt")).unwrap_err();
    assert!(e.contains("/nonexistent/ca.crt") && e.contains("sslrootcert"), "{e}");
    // A mode libpq does not know.
    let e = probe(&q("sslmode=sometimes")).unwrap_err();
    assert!(e.contains("sslmode"), "{e}");
}

#[test]
fn the_binary_uses_pg_variables_and_tls() {
    let db = ScratchDb::new("pgenv");
    let ca = root_cert();
    let mut cmd = Command::new(bin());
    cmd.env_remove("DATABASE_URL")
        .env("PGHOST", "127.0.0.1")
        .env("PGPORT", "5432")
        .env("PGUSER", "postgres")
        .env("PGDATABASE", &db.name)
        .env("PGAPPNAME", "indoorload-pgenv-test")
        .args(["datasets", "list"]);
    if let Some(ca) = &ca {
        cmd.env("PGSSLMODE", "verify-full").env("PGSSLROOTCERT", ca);
    }
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // That database (from PGDATABASE) was migrated: one sql_version row per
    // routine file (six since issues 13 and 15 added 33_points.sql and 34_storeys.sql).
    assert_eq!(db.scalar("SELECT count(*) FROM indoor.sql_version"), indoorload::db::install::ROUTINES.len().to_string());

    // A bad PG variable is named, and the binary fails.
    let out = Command::new(bin()).env_remove("DATABASE_URL").env("PGDATABASE", &db.name).env("PGSSLMODE", "always").args(["datasets", "list"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("$PGSSLMODE"), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn passwords_are_never_printed() {
    for url in [
        "postgres://postgres:s3cretpw@127.0.0.1:notaport/x",
        "postgres://postgres:s3cretpw@127.0.0.1:5432/x?sslmode=maybe",
        "host=127.0.0.1 password=s3cretpw port=many",
        // Parses, but the server refuses or is not there: the connect error names the target without the password.
        "postgres://nobody_here:s3cretpw@127.0.0.1:1/x?connect_timeout=2",
    ] {
        let out = Command::new(bin()).env("DATABASE_URL", url).args(["datasets", "list"]).output().unwrap();
        assert!(!out.status.success(), "{url}");
        let err = String::from_utf8_lossy(&out.stderr);
        let all = format!("{err}{}", String::from_utf8_lossy(&out.stdout));
        assert!(!all.contains("s3cretpw"), "{url}: {all}");
        assert!(err.contains("***"), "{url}: the password's place is shown as ***: {err}");
    }
    // PGPASSWORD is not printed either.
    let out = Command::new(bin())
        .env_remove("DATABASE_URL")
        .env("PGPASSWORD", "s3cretpw")
        .env("PGPORT", "1")
        .env("PGCONNECT_TIMEOUT", "2")
        .args(["datasets", "list"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("s3cretpw"));
}

#[test]
fn sessions_get_timeouts_with_defaults_and_flags() {
    let url = format!("{}/postgres", server());
    let (_, lock, stmt) = probe(&url).unwrap();
    assert_eq!((lock.as_str(), stmt.as_str()), ("1min", "1h"), "defaults");
    // PGOPTIONS / options= come last and win.
    let (_, lock, _) = probe(&format!("{url}?options=-c%20lock_timeout%3D5s")).unwrap();
    assert_eq!(lock, "5s");
    // Bad flag values are refused before connecting.
    let out = Command::new(bin()).env("DATABASE_URL", &url).args(["--lock-timeout", "5 minutes", "datasets", "list"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--lock-timeout"), "{}", String::from_utf8_lossy(&out.stderr));
    // The flags reach the server: a lock wait gives up after --lock-timeout.
    let db = ScratchDb::new("locktimeout");
    let out = Command::new(bin()).env("DATABASE_URL", &db.url).args(["datasets", "list"]).output().unwrap();
    assert!(out.status.success());
    let mut holder = Command::new("psql")
        .args([&db.url, "-qAt", "-c", "BEGIN; LOCK TABLE indoor.dataset IN ACCESS EXCLUSIVE MODE; SELECT pg_sleep(8); COMMIT;"])
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let t = std::time::Instant::now();
    let out = Command::new(bin()).env("DATABASE_URL", &db.url).args(["--lock-timeout", "500ms", "datasets", "list"]).output().unwrap();
    let took = t.elapsed();
    let _ = holder.kill();
    let _ = holder.wait();
    assert!(!out.status.success(), "the table was locked");
    assert!(String::from_utf8_lossy(&out.stderr).contains("lock timeout"), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(took.as_secs_f64() < 5.0, "gave up after the lock timeout, not the 8 s lock: {took:?}");
}
