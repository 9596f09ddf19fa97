//! `indoorload`: parse flags, run, print the error chain once, exit code.
//!
//! The command-line glue lives in the binary, not the library: [`cli`] (clap
//! flags), [`commands`] (each subcommand resolved and run) and [`demo`]
//! (`simulate`, `demo`); `anyhow` is used here only.

mod cli;
mod commands;
mod demo;

use clap::Parser;
use std::process::ExitCode;

use cli::{Cli, Command, DatasetsAction};

/// Print a line on stdout, returning the write error (a closed pipe) instead of panicking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
    }};
}

/// Run one parsed command line.
async fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let session = cli.session();
    session.validate().map_err(anyhow::Error::msg)?;
    indoorload::db::set_session(session);
    let url = cli.database_url();
    let url = &url;
    match cli.command {
        Command::Ingest(a) => commands::ingest_cmd(url, a).await.map(|_| ExitCode::SUCCESS),
        Command::Process(a) => commands::process_cmd(url, a).await,
        Command::Export(a) => commands::export_cmd(url, a).await,
        Command::Route(a) => commands::route_cmd(url, a).await,
        Command::Plot(a) => commands::plot_cmd(url, a).await,
        Command::Simulate(a) => demo::simulate_cmd(a),
        Command::Demo(a) => demo::demo_cmd(url, a).await,
        Command::Datasets { action } => commands::datasets_cmd(url, action.unwrap_or(DatasetsAction::List)).await,
    }
}

/// `e` and its causes, each once: a cause whose text its error's message
/// already ends with (a stage error that shows its cause) is not repeated.
fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for c in e.chain() {
        let text = c.to_string();
        if out.ends_with(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

/// A write to a reader that went away (`indoorload datasets list | head -1`): not a failure.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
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
        let watcher = tokio::spawn(commands::watch_signals(url.clone()));
        let r = run(cli).await;
        watcher.abort();
        match r {
            Ok(code) => code,
            Err(e) if indoorload::interrupt::cancelled() => {
                tracing::debug!("stopped: {e:#}");
                commands::cleanup_after_interrupt(&url).await;
                eprintln!("interrupted: the partial work is removed, earlier datasets are as they were");
                ExitCode::from(indoorload::interrupt::exit_code())
            }
            Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {}", message(&e));
                tracing::debug!("peak memory: {} MiB", indoorload::stage::peak_rss_bytes() >> 20);
                ExitCode::FAILURE
            }
        }
    })
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn an_error_shows_each_cause_once() {
        let stage = indoorload::error::Error::Stage {
            stage: indoorload::stage::Stage::Walkable,
            source: indoorload::error::ExtractError::Empty { stage: "walkable", message: "no floor found".into() },
        };
        let e = anyhow::Error::new(stage).context("extraction");
        assert_eq!(message(&e), "extraction: stage walkable: no floor found");
        let io = anyhow::Error::new(std::io::Error::other("disk full")).context("writing x");
        assert_eq!(message(&io), "writing x: disk full");
    }
}
