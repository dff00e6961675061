//! Unix manners of every command: a closed stdout is a quiet success, and Ctrl-C or SIGTERM
//! leaves no temporary file.

use std::io;

/// Install the process-wide handlers: on Ctrl-C or SIGTERM the temporary files of the writes
/// under way are removed and the process exits with 130; a `println!` that panics because
/// stdout's reader went away (in code that does not return its write errors) exits 0 quietly,
/// and one on a full device exits 1 with an error line.
pub fn install() {
    // Without a handler (another one installed) the default of the signal applies.
    let _ = ctrlc::set_handler(|| {
        algobs_io::write::remove_temporary_files();
        std::process::exit(130);
    });
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let text = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(why) = text.strip_prefix("failed printing to stdout: ") {
            if why.starts_with("Broken pipe") {
                std::process::exit(0);
            }
            // A full disk or device (`> /dev/full`): an error line, not a backtrace.
            eprintln!("error: writing to stdout: {why}");
            std::process::exit(1);
        }
        default(info);
    }));
}

/// Whether an error is (or was caused by) writing to a pipe whose reader is gone.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<io::Error>()
            .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    })
}
