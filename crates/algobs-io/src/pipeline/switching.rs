//! A heuristic of the pipeline: an input that only switches between a few levels (a
//! controller's output, a PWM duty, a relay) read with the smooth input model.
//!
//! The smooth model interpolates the input linearly between rows, so each jump of a held
//! input becomes a ramp over one step: an input error of about half the jump for half a step
//! at every switch, which the window cannot absorb where it holds the switch. Such an input
//! is modelled exactly by the held model. The check looks at the good rows until the input
//! has taken more than [`LEVELS`] distinct values (then it is not a switching input) or has
//! changed [`JUMPS`] times between at most that many (then it says so), within the first
//! [`ROWS`].

use crate::words::{self, Opt};

/// Rows looked at, at most.
pub const ROWS: u64 = 100_000;
/// The most distinct input values of a switching input.
pub const LEVELS: usize = 3;
/// The fewest changes between them.
pub const JUMPS: u64 = 4;

/// The check's state (see the module docs).
#[derive(Clone, Debug, Default)]
pub struct SwitchingInput {
    levels: Vec<f64>,
    jumps: u64,
    rows: u64,
    last: Option<f64>,
    done: bool,
}

impl SwitchingInput {
    /// The input of the next good row; the warning (naming `source`) when the check
    /// concludes that the input switches.
    pub fn push(&mut self, input: f64, source: &str) -> Option<String> {
        if self.done {
            return None;
        }
        self.rows += 1;
        if !self.levels.contains(&input) {
            self.levels.push(input);
            if self.levels.len() > LEVELS {
                self.done = true;
                return None;
            }
        }
        if self.last.is_some_and(|l| l != input) {
            self.jumps += 1;
        }
        self.last = Some(input);
        if self.jumps < JUMPS {
            self.done = self.rows >= ROWS;
            return None;
        }
        self.done = true;
        Some(format!(
            "{}the input takes only {} values over its first {} rows and jumps between them {} times: if it is held between rows (a controller's output, a PWM duty), {} models it exactly, where the smooth model interpolates each jump",
            words::of(source),
            self.levels.len(),
            self.rows,
            self.jumps,
            words::choice(Opt::InputModel, "hold")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(inputs: impl Iterator<Item = f64>) -> Option<String> {
        let mut s = SwitchingInput::default();
        inputs.filter_map(|u| s.push(u, "log")).next()
    }

    #[test]
    fn a_square_wave_is_said_a_sine_and_a_constant_are_not() {
        let square = run((0..3000).map(|k| if (k / 250) % 2 == 0 { 0.5 } else { -0.5 }));
        assert!(square.unwrap().contains("hold"));
        assert!(run((0..3000).map(|k| (k as f64 * 1e-3).sin())).is_none());
        assert!(run((0..3000).map(|_| 0.8)).is_none());
        // Two switches only: not enough to say.
        assert!(
            run((0..3000).map(|k| if (1000..1500).contains(&k) { 1.0 } else { 0.0 })).is_none()
        );
    }
}
