//! The `tabletop` binary: parse, dispatch, print once, exit with the contract's code.

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;
use tabletop::cli::{dispatch, Cli};

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    // Ctrl-C: runs stop at the next step, finish their logs, and the process exits 130.
    let _ = ctrlc::set_handler(|| {
        tabletop::cli::INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst);
    });
    match dispatch(&cli) {
        Ok(out) => {
            let mut stdout = std::io::stdout().lock();
            if cli.json {
                let _ = writeln!(
                    stdout,
                    "{}",
                    serde_json::to_string_pretty(&out.json).unwrap_or_default()
                );
                if !cli.quiet && !out.text.is_empty() {
                    eprintln!("{}", out.text.trim_end());
                }
            } else if !out.text.is_empty() {
                let _ = writeln!(stdout, "{}", out.text.trim_end());
            }
            ExitCode::from(out.code)
        }
        Err(e) => {
            if cli.json {
                let doc = serde_json::json!({"error": e.to_string(), "exit_code": e.exit_code()});
                println!("{}", serde_json::to_string_pretty(&doc).unwrap_or_default());
            }
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
