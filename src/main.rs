//! `indoorload`: parse flags, run, print the error chain once, exit code.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = indoorload::cli::Cli::parse();
    let level = if cli.quiet { "warn" } else { "info" };
    let filter = tracing_subscriber::EnvFilter::try_from_env("INDOORLOAD_LOG")
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(format!("indoorload={level},warn")));
    tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr).with_target(false).init();
    let rt = match tokio::runtime::Builder::new_multi_thread().enable_all().build() {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("error: cannot start the runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    let url = cli.database_url();
    rt.block_on(async move {
        // On a worker thread: seen even while a CPU stage runs on this one.
        let watcher = tokio::spawn(indoorload::commands::watch_signals(url.clone()));
        let r = indoorload::commands::run(cli).await;
        watcher.abort();
        match r {
            Ok(code) => code,
            Err(e) if indoorload::interrupt::cancelled() => {
                tracing::debug!("stopped: {e:#}");
                indoorload::commands::cleanup_after_interrupt(&url).await;
                eprintln!("interrupted: the partial work is removed, earlier datasets are as they were");
                ExitCode::from(indoorload::interrupt::exit_code())
            }
            Err(e) => {
                eprintln!("error: {e:#}");
                ExitCode::FAILURE
            }
        }
    })
}
