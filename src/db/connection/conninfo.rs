//! Connection parameters as libpq reads them: a URL
//! (`postgres://user:password@host:port/dbname?sslmode=verify-full&sslrootcert=ca.crt`)
//! or `key=value` words (`host=db.example port=5432 sslmode=require`), with
//! what is left out taken from the `PG*` environment variables, then from
//! indoorload's defaults (contract: `postgres://postgres@127.0.0.1:5432/indoorload`).
//!
//! # TLS (`sslmode`, libpq's meaning)
//! | sslmode | TLS | checks |
//! |---|---|---|
//! | `disable` | never | – |
//! | `allow`, `prefer` (default) | when the server offers it | none |
//! | `require` | always | none; with `sslrootcert` given: as `verify-ca` |
//! | `verify-ca` | always | certificate chain against `sslrootcert` |
//! | `verify-full` | always | chain and the host name (or IP address) |
//!
//! `sslrootcert` defaults to `~/.postgresql/root.crt`; `sslrootcert=system`
//! trusts the system's roots. TLS is native-tls (OpenSSL on Linux) through
//! `postgres-native-tls`, both kept with rust-postgres ([`super::tls`]).
//!
//! # Session settings
//! Every connection starts with `statement_timeout`, `lock_timeout` and
//! `idle_in_transaction_session_timeout` from [`SessionSettings`] (flags
//! `--statement-timeout`, `--lock-timeout`, `--idle-in-transaction-timeout`),
//! passed in the startup packet like `PGOPTIONS`.
//!
//! # Passwords
//! Nothing here ever formats a password: errors name the parameter and
//! [`redact`] / [`ConnInfo::redacted`] replace it by `***`.
//!
//! # Examples
//! ```
//! use indoorload::db::conninfo::{ConnInfo, SslMode};
//! let c = ConnInfo::parse("postgres://me:secret@db.example:6432/scans?sslmode=verify-full").unwrap();
//! assert_eq!(c.sslmode, Some(SslMode::VerifyFull));
//! assert_eq!(c.redacted(), "postgres://me:***@db.example:6432/scans?sslmode=verify-full");
//! ```

use std::time::Duration;

/// A connection string that cannot be used. Never holds the password.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ConnError {
    /// The string does not parse.
    #[error("bad database URL {redacted}: {message}")]
    Syntax {
        /// The string with any password replaced by `***`.
        redacted: String,
        /// What is wrong.
        message: String,
    },
    /// A TLS root certificate cannot be read or used.
    #[error("sslrootcert {path}: {message}")]
    RootCert {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
}

/// libpq's `sslmode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SslMode {
    /// No TLS.
    Disable,
    /// libpq tries plaintext first; here as `prefer`.
    Allow,
    /// TLS when the server offers it, no checks (libpq's default).
    Prefer,
    /// TLS, no checks (unless `sslrootcert` is given: then as `verify-ca`).
    Require,
    /// TLS, certificate chain checked.
    VerifyCa,
    /// TLS, chain and host name checked.
    VerifyFull,
}

impl SslMode {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "disable" => Self::Disable,
            "allow" => Self::Allow,
            "prefer" => Self::Prefer,
            "require" => Self::Require,
            "verify-ca" => Self::VerifyCa,
            "verify-full" => Self::VerifyFull,
            _ => return None,
        })
    }

    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Self::Disable => "disable",
            Self::Allow => "allow",
            Self::Prefer => "prefer",
            Self::Require => "require",
            Self::VerifyCa => "verify-ca",
            Self::VerifyFull => "verify-full",
        }
    }
}

/// Per-session limits set on every connection (PostgreSQL duration syntax:
/// `500ms`, `30s`, `5min`, `1h`; `0` turns a limit off).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SessionSettings {
    /// `statement_timeout` (default `1h`: no single statement of a load runs that long;
    /// index builds of a 200 M-point scan take minutes).
    pub statement_timeout: String,
    /// `lock_timeout` (default `1min`: a DDL step waiting behind another session gives up
    /// instead of queueing every reader behind it).
    pub lock_timeout: String,
    /// `idle_in_transaction_session_timeout` (default `30min`: the extraction computes
    /// between statements of its transaction; a stuck client does not hold locks for ever).
    pub idle_in_transaction_timeout: String,
    /// `lock_timeout` of the brief publishing steps (default `500ms`, below the
    /// server's `deadlock_timeout` of 1 s): attaching partitions, switching a
    /// dataset's name, dropping a replaced or dropped dataset's partitions. A
    /// step that waits longer gives up (readers queued behind its lock go on)
    /// and is tried again ([`Self::publish_attempts`]).
    pub publish_lock_timeout: String,
    /// How often a brief publishing step is tried before the command gives up
    /// (default 20, with a growing pause of 100 ms, 200 ms … at most 2 s between).
    pub publish_attempts: u32,
}

impl Default for SessionSettings {
    fn default() -> Self {
        Self {
            statement_timeout: "1h".into(),
            lock_timeout: "1min".into(),
            idle_in_transaction_timeout: "30min".into(),
            publish_lock_timeout: "500ms".into(),
            publish_attempts: 20,
        }
    }
}

impl SessionSettings {
    /// Check every value is a PostgreSQL duration (digits and an optional unit).
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("--statement-timeout", &self.statement_timeout),
            ("--lock-timeout", &self.lock_timeout),
            ("--idle-in-transaction-timeout", &self.idle_in_transaction_timeout),
            ("--publish-lock-timeout", &self.publish_lock_timeout),
        ] {
            let digits = v.trim_end_matches(|c: char| c.is_ascii_alphabetic());
            let unit = &v[digits.len()..];
            if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) || !["", "ms", "s", "min", "h", "d"].contains(&unit) {
                return Err(format!("{name} {v:?}: expected a duration such as 500ms, 30s, 5min, 1h or 0 (off)"));
            }
        }
        if self.publish_attempts == 0 {
            return Err("--publish-attempts 0: a publishing step must be tried at least once".into());
        }
        Ok(())
    }

    /// The startup `options` (`-c name=value …`).
    pub fn options(&self) -> String {
        format!(
            "-c statement_timeout={} -c lock_timeout={} -c idle_in_transaction_session_timeout={}",
            self.statement_timeout, self.lock_timeout, self.idle_in_transaction_timeout
        )
    }
}

/// Connection parameters (unset: from the environment, then the defaults).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ConnInfo {
    /// `host` (name, IP address, or a Unix socket directory starting with `/`).
    pub host: Option<String>,
    /// `hostaddr`: the IP address to connect to, `host` then only names it for TLS.
    pub hostaddr: Option<String>,
    /// `port`.
    pub port: Option<u16>,
    /// `user`.
    pub user: Option<String>,
    /// `password`.
    pub password: Option<String>,
    /// `dbname`.
    pub dbname: Option<String>,
    /// `sslmode`.
    pub sslmode: Option<SslMode>,
    /// `sslrootcert`.
    pub sslrootcert: Option<String>,
    /// `application_name`.
    pub application_name: Option<String>,
    /// `connect_timeout` in seconds.
    pub connect_timeout: Option<u64>,
    /// `options` (`-c name=value …`).
    pub options: Option<String>,
}

/// `s` with any password replaced by `***` (for strings that do not parse).
pub fn redact(s: &str) -> String {
    let mut out = s.to_string();
    // URL: scheme://user:PASSWORD@host
    if let Some(p) = out.find("://") {
        let rest = &out[p + 3..];
        let end = rest.find(['/', '?']).unwrap_or(rest.len());
        if let Some(at) = rest[..end].rfind('@')
            && let Some(colon) = rest[..at].find(':')
        {
            out = format!("{}{}:***{}", &out[..p + 3], &rest[..colon], &rest[at..]);
        }
    }
    // password=… as a query parameter or a key=value word (quoted or not).
    let lower = out.to_ascii_lowercase();
    if let Some(i) = lower.find("password") {
        let after = &out[i + 8..];
        let eq = after.len() - after.trim_start().len();
        if after.trim_start().starts_with('=') {
            let start = i + 8 + eq + 1;
            let tail = &out[start..];
            let skip = tail.len() - tail.trim_start().len();
            let v = &tail[skip..];
            let len = if let Some(q) = v.strip_prefix('\'') {
                let mut n = 1;
                let mut esc = false;
                for c in q.chars() {
                    n += c.len_utf8();
                    if esc {
                        esc = false;
                    } else if c == '\\' {
                        esc = true;
                    } else if c == '\'' {
                        break;
                    }
                }
                n
            } else {
                v.find(|c: char| c.is_whitespace() || c == '&').unwrap_or(v.len())
            };
            out = format!("{}***{}", &out[..start + skip], &out[start + skip + len..]);
        }
    }
    out
}

fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let h = s.get(i + 1..i + 3).and_then(|h| u8::from_str_radix(h, 16).ok()).ok_or("bad percent-encoding")?;
            out.push(h);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "percent-encoding is not UTF-8".to_string())
}

fn percent_encode(s: &str) -> String {
    s.bytes()
        .map(|b| if b.is_ascii_alphanumeric() || b"-._~".contains(&b) { (b as char).to_string() } else { format!("%{b:02X}") })
        .collect()
}

impl ConnInfo {
    /// Parse a URL or `key=value` words (empty: everything from the environment/defaults).
    pub fn parse(s: &str) -> Result<Self, ConnError> {
        let err = |message: String| ConnError::Syntax { redacted: redact(s), message };
        let s = s.trim();
        let mut c = ConnInfo::default();
        if s.is_empty() {
            return Ok(c);
        }
        let pairs: Vec<(String, String)> = if let Some(rest) = s.strip_prefix("postgresql://").or_else(|| s.strip_prefix("postgres://")) {
            let (main, query) = match rest.split_once('?') {
                Some((m, q)) => (m, Some(q)),
                None => (rest, None),
            };
            let (authority, path) = match main.split_once('/') {
                Some((a, p)) => (a, Some(p)),
                None => (main, None),
            };
            let (userinfo, hostport) = match authority.rsplit_once('@') {
                Some((u, h)) => (Some(u), h),
                None => (None, authority),
            };
            let mut pairs = Vec::new();
            if let Some(u) = userinfo {
                let (user, pw) = match u.split_once(':') {
                    Some((a, b)) => (a, Some(b)),
                    None => (u, None),
                };
                if !user.is_empty() {
                    pairs.push(("user".into(), percent_decode(user).map_err(|m| err(format!("user: {m}")))?));
                }
                if let Some(pw) = pw {
                    pairs.push(("password".into(), percent_decode(pw).map_err(|_| err("password: bad percent-encoding".into()))?));
                }
            }
            let (host, port) = if let Some(h) = hostport.strip_prefix('[') {
                let (h, after) = h.split_once(']').ok_or_else(|| err("unclosed [ in the host".into()))?;
                (h.to_string(), after.strip_prefix(':').map(str::to_string))
            } else {
                match hostport.rsplit_once(':') {
                    Some((h, p)) => (h.to_string(), Some(p.to_string())),
                    None => (hostport.to_string(), None),
                }
            };
            if !host.is_empty() {
                pairs.push(("host".into(), percent_decode(&host).map_err(|m| err(format!("host: {m}")))?));
            }
            if let Some(p) = port.filter(|p| !p.is_empty()) {
                pairs.push(("port".into(), p));
            }
            if let Some(db) = path.filter(|p| !p.is_empty()) {
                pairs.push(("dbname".into(), percent_decode(db).map_err(|m| err(format!("dbname: {m}")))?));
            }
            for kv in query.unwrap_or("").split('&').filter(|kv| !kv.is_empty()) {
                let (k, v) = kv.split_once('=').ok_or_else(|| err(format!("query parameter {:?} has no value", redact(kv))))?;
                let v = percent_decode(v).map_err(|m| err(format!("{k}: {m}")))?;
                pairs.push((k.to_string(), v));
            }
            pairs
        } else if s.contains('=') {
            Self::words(s).map_err(err)?
        } else {
            return Err(err("expected postgres://… or key=value words".into()));
        };
        for (k, v) in pairs {
            c.set(&k, v).map_err(err)?;
        }
        Ok(c)
    }

    /// libpq's `key=value` words: values may be single-quoted with `\` escapes.
    fn words(s: &str) -> Result<Vec<(String, String)>, String> {
        let mut out = Vec::new();
        let mut it = s.chars().peekable();
        loop {
            while it.peek().is_some_and(|c| c.is_whitespace()) {
                it.next();
            }
            if it.peek().is_none() {
                return Ok(out);
            }
            let mut key = String::new();
            while let Some(&c) = it.peek() {
                if c == '=' || c.is_whitespace() {
                    break;
                }
                key.push(c);
                it.next();
            }
            while it.peek().is_some_and(|c| c.is_whitespace()) {
                it.next();
            }
            if it.next() != Some('=') {
                return Err(format!("{key:?} is not followed by ="));
            }
            while it.peek().is_some_and(|c| c.is_whitespace()) {
                it.next();
            }
            let mut v = String::new();
            if it.peek() == Some(&'\'') {
                it.next();
                loop {
                    match it.next() {
                        None => return Err(format!("unterminated quoted value of {key}")),
                        Some('\\') => v.extend(it.next()),
                        Some('\'') => break,
                        Some(c) => v.push(c),
                    }
                }
            } else {
                while let Some(&c) = it.peek() {
                    if c.is_whitespace() {
                        break;
                    }
                    if c == '\\' {
                        it.next();
                        v.extend(it.next());
                    } else {
                        v.push(c);
                        it.next();
                    }
                }
            }
            out.push((key, v));
        }
    }

    /// Set one libpq parameter; the error never contains the value of `password`.
    fn set(&mut self, key: &str, v: String) -> Result<(), String> {
        match key {
            "host" => self.host = Some(v),
            "hostaddr" => {
                v.parse::<std::net::IpAddr>().map_err(|_| format!("hostaddr {v:?} is not an IP address"))?;
                self.hostaddr = Some(v)
            }
            "port" => self.port = Some(v.parse().map_err(|_| format!("port {v:?} is not a number from 1 to 65535"))?),
            "user" => self.user = Some(v),
            "password" => self.password = Some(v),
            "dbname" => self.dbname = Some(v),
            "sslmode" => {
                self.sslmode = Some(
                    SslMode::parse(&v).ok_or_else(|| format!("sslmode {v:?}: expected disable, allow, prefer, require, verify-ca or verify-full"))?,
                )
            }
            "sslrootcert" => self.sslrootcert = Some(v),
            "application_name" => self.application_name = Some(v),
            "connect_timeout" => self.connect_timeout = Some(v.parse().map_err(|_| format!("connect_timeout {v:?} is not a number of seconds"))?),
            "options" => self.options = Some(v),
            other => return Err(format!("unknown connection parameter {other:?}")),
        }
        Ok(())
    }

    /// Fill what is unset from libpq's environment variables (`PGHOST`,
    /// `PGHOSTADDR`, `PGPORT`, `PGUSER`, `PGPASSWORD`, `PGDATABASE`,
    /// `PGSSLMODE`, `PGSSLROOTCERT`, `PGAPPNAME`, `PGCONNECT_TIMEOUT`,
    /// `PGOPTIONS`), read through `env`.
    pub fn with_env(mut self, env: impl Fn(&str) -> Option<String>) -> Result<Self, ConnError> {
        let mut base = ConnInfo::default();
        for (var, key) in [
            ("PGHOST", "host"),
            ("PGHOSTADDR", "hostaddr"),
            ("PGPORT", "port"),
            ("PGUSER", "user"),
            ("PGPASSWORD", "password"),
            ("PGDATABASE", "dbname"),
            ("PGSSLMODE", "sslmode"),
            ("PGSSLROOTCERT", "sslrootcert"),
            ("PGAPPNAME", "application_name"),
            ("PGCONNECT_TIMEOUT", "connect_timeout"),
            ("PGOPTIONS", "options"),
        ] {
            if let Some(v) = env(var).filter(|v| !v.is_empty()) {
                base.set(key, v).map_err(|m| ConnError::Syntax { redacted: format!("${var}"), message: m })?;
            }
        }
        macro_rules! fill {
            ($($f:ident),*) => { $( if self.$f.is_none() { self.$f = base.$f.take(); } )* };
        }
        fill!(host, hostaddr, port, user, password, dbname, sslmode, sslrootcert, application_name, connect_timeout, options);
        Ok(self)
    }

    /// Host, port, database: what error messages name.
    pub fn target(&self) -> String {
        format!(
            "{}:{}/{}",
            self.host.as_deref().unwrap_or("127.0.0.1"),
            self.port.unwrap_or(5432),
            self.dbname.as_deref().unwrap_or("indoorload")
        )
    }

    /// A URL of these parameters with the password as `***`.
    pub fn redacted(&self) -> String {
        let mut s = String::from("postgres://");
        if let Some(u) = &self.user {
            s += &percent_encode(u);
            if self.password.is_some() {
                s += ":***";
            }
            s += "@";
        }
        if let Some(h) = &self.host {
            s += &if h.contains(':') { format!("[{h}]") } else { percent_encode(h) };
        }
        if let Some(p) = self.port {
            s += &format!(":{p}");
        }
        if let Some(d) = &self.dbname {
            s += &format!("/{}", percent_encode(d));
        }
        let mut q = Vec::new();
        if let Some(m) = self.sslmode {
            q.push(format!("sslmode={}", m.as_str()));
        }
        if let Some(r) = &self.sslrootcert {
            q.push(format!("sslrootcert={}", percent_encode(r)));
        }
        if let Some(a) = &self.hostaddr {
            q.push(format!("hostaddr={a}"));
        }
        if !q.is_empty() {
            s += &format!("?{}", q.join("&"));
        }
        s
    }

    /// The effective TLS mode (`require` with a root certificate is `verify-ca`, as in libpq).
    pub fn effective_sslmode(&self) -> SslMode {
        match self.sslmode.unwrap_or(SslMode::Prefer) {
            SslMode::Require if self.sslrootcert.is_some() => SslMode::VerifyCa,
            m => m,
        }
    }

    /// The tokio-postgres configuration (indoorload's defaults for what is unset)
    /// with `session`'s limits.
    pub fn to_config(&self, session: &SessionSettings) -> tokio_postgres::Config {
        let mut cfg = tokio_postgres::Config::new();
        let host = self.host.as_deref().unwrap_or("127.0.0.1");
        if host.starts_with('/') {
            cfg.host_path(host);
        } else {
            cfg.host(host);
        }
        if let Some(a) = self.hostaddr.as_deref().and_then(|a| a.parse().ok()) {
            cfg.hostaddr(a);
        }
        cfg.port(self.port.unwrap_or(5432));
        cfg.user(self.user.as_deref().unwrap_or("postgres"));
        if let Some(p) = &self.password {
            cfg.password(p.as_bytes());
        }
        cfg.dbname(self.dbname.as_deref().unwrap_or("indoorload"));
        cfg.application_name(self.application_name.as_deref().unwrap_or("indoorload"));
        cfg.connect_timeout(Duration::from_secs(self.connect_timeout.filter(|t| *t > 0).unwrap_or(10)));
        let mut options = session.options();
        if let Some(o) = &self.options {
            // The user's options last: they win.
            options = format!("{options} {o}");
        }
        cfg.options(&options);
        cfg.ssl_mode(match self.effective_sslmode() {
            SslMode::Disable => tokio_postgres::config::SslMode::Disable,
            SslMode::Allow | SslMode::Prefer => tokio_postgres::config::SslMode::Prefer,
            SslMode::Require | SslMode::VerifyCa | SslMode::VerifyFull => tokio_postgres::config::SslMode::Require,
        });
        cfg
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn urls_and_words_parse_like_libpq() {
        let c = ConnInfo::parse("postgresql://u%40x:p%3Aw@[::1]:6000/my%20db?sslmode=require&sslrootcert=/tmp/ca.crt&application_name=qgis").unwrap();
        assert_eq!(c.user.as_deref(), Some("u@x"));
        assert_eq!(c.password.as_deref(), Some("p:w"));
        assert_eq!(c.host.as_deref(), Some("::1"));
        assert_eq!(c.port, Some(6000));
        assert_eq!(c.dbname.as_deref(), Some("my db"));
        assert_eq!(c.effective_sslmode(), SslMode::VerifyCa, "require + sslrootcert = verify-ca (libpq)");
        let w = ConnInfo::parse("host=/var/run/postgresql dbname=x password='a b\\'c' sslmode=verify-full").unwrap();
        assert_eq!(w.password.as_deref(), Some("a b'c"));
        assert_eq!(w.host.as_deref(), Some("/var/run/postgresql"));
        assert_eq!(w.sslmode, Some(SslMode::VerifyFull));
        assert_eq!(ConnInfo::parse("").unwrap(), ConnInfo::default());
        let d = ConnInfo::parse("postgres://postgres@127.0.0.1:5432/indoorload").unwrap();
        assert_eq!(d.target(), "127.0.0.1:5432/indoorload");
    }

    #[test]
    fn bad_strings_never_show_the_password() {
        for bad in [
            "postgres://me:s3cret@host:notaport/db",
            "postgres://me:s3cret@host/db?sslmode=sometimes",
            "postgres://me:s3cret@host/db?nonsense=1",
            "host=x password=s3cret port=abc",
            "host=x password='s3cret and more' sslmode=bogus",
            "postgres://me:s3cret@host/db?password=s3cret&port=x",
        ] {
            let e = ConnInfo::parse(bad).unwrap_err().to_string();
            assert!(!e.contains("s3cret"), "{bad} -> {e}");
            assert!(e.contains("***"), "{bad} -> {e}");
        }
        assert_eq!(redact("postgres://a:b@c/d"), "postgres://a:***@c/d");
        assert_eq!(redact("no password here"), "no password here");
        let c = ConnInfo::parse("postgres://me:s3cret@h/db").unwrap();
        assert!(!c.redacted().contains("s3cret"));
        assert!(!format!("{:?}", c.to_config(&SessionSettings::default())).contains("s3cret"), "tokio-postgres redacts too");
    }

    #[test]
    fn environment_fills_what_the_url_leaves_out() {
        let env = |k: &str| match k {
            "PGHOST" => Some("db.example".to_string()),
            "PGPORT" => Some("6432".to_string()),
            "PGUSER" => Some("analyst".to_string()),
            "PGDATABASE" => Some("scans".to_string()),
            "PGSSLMODE" => Some("verify-full".to_string()),
            "PGPASSWORD" => Some("pw".to_string()),
            _ => None,
        };
        let c = ConnInfo::parse("").unwrap().with_env(env).unwrap();
        assert_eq!(c.target(), "db.example:6432/scans");
        assert_eq!((c.user.as_deref(), c.password.as_deref(), c.sslmode), (Some("analyst"), Some("pw"), Some(SslMode::VerifyFull)));
        let c = ConnInfo::parse("postgres://me@other/x?sslmode=disable").unwrap().with_env(env).unwrap();
        assert_eq!(c.target(), "other:6432/x", "the URL wins, the environment fills");
        assert_eq!(c.sslmode, Some(SslMode::Disable));
        let bad = ConnInfo::parse("").unwrap().with_env(|k| (k == "PGSSLMODE").then(|| "yes".to_string()));
        assert!(bad.unwrap_err().to_string().contains("$PGSSLMODE"));
    }

    #[test]
    fn session_settings_are_checked() {
        SessionSettings::default().validate().unwrap();
        let s = SessionSettings { lock_timeout: "5 minutes; drop".into(), ..Default::default() };
        assert!(s.validate().unwrap_err().contains("--lock-timeout"));
        let s = SessionSettings { statement_timeout: "0".into(), lock_timeout: "500ms".into(), idle_in_transaction_timeout: "2h".into(), ..Default::default() };
        s.validate().unwrap();
        assert_eq!(s.options(), "-c statement_timeout=0 -c lock_timeout=500ms -c idle_in_transaction_session_timeout=2h");
        let s = SessionSettings { publish_attempts: 0, ..Default::default() };
        assert!(s.validate().unwrap_err().contains("--publish-attempts"));
        let s = SessionSettings { publish_lock_timeout: "soon".into(), ..Default::default() };
        assert!(s.validate().unwrap_err().contains("--publish-lock-timeout"));
    }
}
