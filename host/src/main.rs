//! The `mortar` command: parsing and exit codes only; the work is in the library.

use std::process::ExitCode;

fn main() -> ExitCode {
    mortar::cli::main()
}
