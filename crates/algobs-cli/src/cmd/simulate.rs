//! `algobs simulate`: a log of the simulated motor, to try the other commands on.

use crate::args::{DriveArg, SimulateArgs};
use algobs::MotorParams;
use algobs_io::sim::log::{Drive, LogSpec, LogSpecError};
use algobs_io::sim::Plant;
use anyhow::Result;

/// Run the command.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let drive = match args.signal {
        DriveArg::Paper => Drive::Paper,
        DriveArg::Sine => Drive::Sine,
        DriveArg::Multisine => Drive::Multisine,
        DriveArg::Steps => Drive::Steps,
    };
    let params = MotorParams::new(args.a, args.b, args.mu)
        .map_err(|e| anyhow::anyhow!("--a {}, --b {}, --mu {}: {e}", args.a, args.b, args.mu))?;
    let mut spec = LogSpec::new(drive);
    let (mean, amplitude, frequency) = drive.defaults();
    spec.plant = Plant {
        offset: args.offset,
        ..Plant::new(params)
    };
    spec.mean = args.mean.unwrap_or(mean);
    spec.amplitude = args.amplitude.unwrap_or(amplitude);
    spec.frequency = args.frequency.unwrap_or(frequency);
    spec.rate = args.rate;
    spec.duration = args.duration;
    spec.noise = args.noise;
    spec.seed = args.seed;
    spec.initial = [args.theta0, 0.0];
    spec.counts = args.counts;
    let traj = spec.run().map_err(flag_words)?;
    let output = args.output.as_ref().filter(|p| p.as_os_str() != "-");
    super::write_output(output, |w| spec.write(&traj, w, args.truth))
}

/// A setting out of range, in the words of the command's options.
fn flag_words(e: LogSpecError) -> anyhow::Error {
    let flag = match e.name {
        "initial position" => "--theta0",
        "initial velocity" => "--theta0",
        "rate" => "--rate",
        "duration" => "--duration",
        "frequency" => "--frequency",
        "noise" => "--noise",
        "mean" => "--mean",
        "amplitude" => "--amplitude",
        "counts" => "--counts",
        "offset" => "--offset",
        other => other,
    };
    anyhow::anyhow!("{flag} {}: {}", e.value, e.rule)
}
