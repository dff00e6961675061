//! The CLI's words for the library's options: its flags (`--time-scale 1e-3`), set once at
//! start-up so that every message of the library names them.

use algobs_io::words::{Opt, Words};

/// The flags: each option's field name with dashes (`time_scale` is `--time-scale`).
pub struct Flags;

impl Words for Flags {
    fn name(&self, o: Opt) -> String {
        format!("--{}", o.field().replace('_', "-"))
    }
}
