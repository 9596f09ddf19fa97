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
        tokio::select! {
            r = indoorload::commands::run(cli) => match r {
                Ok(code) => code,
                Err(e) => {
                    eprintln!("error: {e:#}");
                    ExitCode::FAILURE
                }
            },
            _ = tokio::signal::ctrl_c() => {
                eprintln!("interrupted: removing the partial load");
                indoorload::interrupt::cancel();
                indoorload::commands::cleanup_after_interrupt(&url).await;
                ExitCode::from(130)
            }
        }
    })
}
