//! The TLS connector of a connection's `sslmode` and `sslrootcert` (the
//! table in [`super::conninfo`]): native-tls (OpenSSL on Linux) through
//! `postgres-native-tls`, one connector per process for each pair.

use super::conninfo::{ConnError, ConnInfo, SslMode};

impl ConnInfo {
    /// The TLS connector for this `sslmode`, built once per process for each
    /// (`sslmode`, `sslrootcert`): OpenSSL reads the system's certificate
    /// store for every new context, ~60 ms, and a load opens four connections.
    pub fn tls(&self) -> Result<postgres_native_tls::MakeTlsConnector, ConnError> {
        type Cache = std::sync::Mutex<Vec<((SslMode, Option<String>), postgres_native_tls::MakeTlsConnector)>>;
        static CACHE: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
        let key = (self.effective_sslmode(), self.sslrootcert.clone());
        let cache = CACHE.get_or_init(Default::default);
        if let Some((_, c)) = cache.lock().expect("tls cache").iter().find(|(k, _)| *k == key) {
            return Ok(c.clone());
        }
        let c = self.build_tls()?;
        cache.lock().expect("tls cache").push((key, c.clone()));
        Ok(c)
    }

    fn build_tls(&self) -> Result<postgres_native_tls::MakeTlsConnector, ConnError> {
        let mode = self.effective_sslmode();
        let mut b = native_tls::TlsConnector::builder();
        match mode {
            SslMode::Disable | SslMode::Allow | SslMode::Prefer | SslMode::Require => {
                b.danger_accept_invalid_certs(true).danger_accept_invalid_hostnames(true);
            }
            SslMode::VerifyCa | SslMode::VerifyFull => {
                let path = match &self.sslrootcert {
                    Some(p) => p.clone(),
                    None => std::env::var("HOME").map(|h| format!("{h}/.postgresql/root.crt")).unwrap_or_else(|_| "~/.postgresql/root.crt".into()),
                };
                if path != "system" {
                    let pem = std::fs::read(&path).map_err(|e| ConnError::RootCert {
                        path: path.clone(),
                        message: format!(
                            "{e}; sslmode={} needs the server's root certificate: give sslrootcert=FILE (or PGSSLROOTCERT), or sslrootcert=system",
                            mode.as_str()
                        ),
                    })?;
                    let certs = native_tls::Certificate::stack_from_pem(&pem)
                        .map_err(|e| ConnError::RootCert { path: path.clone(), message: format!("not PEM certificates: {e}") })?;
                    if certs.is_empty() {
                        return Err(ConnError::RootCert { path, message: "holds no PEM certificate".into() });
                    }
                    b.disable_built_in_roots(true);
                    for c in certs {
                        b.add_root_certificate(c);
                    }
                }
                if mode == SslMode::VerifyCa {
                    b.danger_accept_invalid_hostnames(true);
                }
            }
        }
        let c = b.build().map_err(|e| ConnError::RootCert { path: self.sslrootcert.clone().unwrap_or_default(), message: e.to_string() })?;
        Ok(postgres_native_tls::MakeTlsConnector::new(c))
    }
}
