//! The `mortar` command: parsing and exit codes only; the work is in the library.

use std::process::ExitCode;

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so a print to a closed pipe (`mortar check … | head`) would
    // panic; with the default action the command ends as Unix tools do.
    // SAFETY: at the start of main, before any thread: nothing else handles signals.
    #[allow(unsafe_code)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    mortar::cli::main()
}
