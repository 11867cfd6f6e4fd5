//! Observers of one's own, written outside the library and run on a scene: one writes a
//! CSV time series, one stops the run when the pack is at rest.
//!
//! ```text
//! cargo run --release --example custom_observer [-- --out DIR]
//! ```
//!
//! An [`Observer`] is called after the steps it asks for ([`Observer::interval`]) with
//! read-only access to the simulation. It returns a [`Flow`] (go on, or stop the run) or an
//! error, which ends the run with that error: an observer that writes a file fails the run
//! when the disk is full instead of losing the output silently. Observers combine in a
//! tuple, each at its own interval; [`Every`] sets the interval of one that does not.
//! Written against [`SimulationView`], an observer works on any simulation, whatever its
//! laws, cohesion model or integrator.
//!
//! The scene: squares dropped into a box settle under gravity and damped contacts. The
//! example writes `energy.csv` (time, kinetic energy, energy balance) and stops when the
//! kinetic energy has fallen below a millionth of what the fall released.

mod common;

use std::io::Write;

use dem_core::prelude::*;

/// Writes one CSV row per call: time (s), kinetic energy (J), and the ledger's balance (J),
/// kinetic + elastic + dissipated − external work, which stays near zero when every term
/// is accounted for.
struct EnergyCsv<W: Write> {
    out: W,
    rows: usize,
}

impl<W: Write> EnergyCsv<W> {
    fn new(mut out: W) -> std::io::Result<Self> {
        writeln!(out, "time_s,kinetic_J,balance_J")?;
        Ok(Self { out, rows: 0 })
    }
}

impl<S: SimulationView, W: Write> Observer<S> for EnergyCsv<W> {
    fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
        let e = sim.energy();
        writeln!(self.out, "{},{},{}", sim.time(), e.kinetic, e.balance())?;
        self.rows += 1;
        Ok(Flow::Continue)
    }
}

/// Stops the run once the kinetic energy is below `fraction` of the largest seen.
struct AtRest {
    fraction: f64,
    peak: f64,
}

impl<S: SimulationView> Observer<S> for AtRest {
    fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
        let kinetic = sim.energy().kinetic;
        self.peak = self.peak.max(kinetic);
        Ok(if self.peak > 0.0 && kinetic < self.fraction * self.peak {
            Flow::Stop
        } else {
            Flow::Continue
        })
    }

    /// The test costs a sum over the particles: every 100 steps is enough.
    fn interval(&self) -> u64 {
        100
    }
}

const DT: f64 = 1e-5;
const MAX_STEPS: u64 = 200_000;

/// Nine squares stacked loosely in a box 3.5 cm wide.
fn scene() -> Result<Simulation<Composite<TillemansHerrmann, CoulombSpring>>, DemError> {
    let law = Composite::new(
        TillemansHerrmann::new(1e7, 3e3)?,
        CoulombSpring::new(5e6, 0.5)?,
    );
    let square = ConvexPolygon::rectangle(0.01, 0.01)?;
    let particles = (0..9).map(|k| {
        let at = DVec2::new(
            0.012 * (k % 3) as f64 - 0.012,
            0.008 + 0.013 * (k / 3) as f64,
        );
        Particle::new(square.clone(), Pose::new(at, 0.1 * k as f64), 2500.0)
    });
    Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .wall(Wall::half_plane(DVec2::new(-0.0175, 0.0), DVec2::X)?)
        .wall(Wall::half_plane(DVec2::new(0.0175, 0.0), -DVec2::X)?)
        .gravity(DVec2::new(0.0, -9.81))
        .dt(DT)
        .build()
}

/// Settles the scene, writing the energy every `every` steps to `out`; returns the steps
/// taken and the rows written.
fn settle<W: Write>(out: W, every: u64) -> Result<(u64, usize), DemError> {
    let mut sim = scene()?;
    let mut observers = (
        Every::new(every, EnergyCsv::new(out)?),
        AtRest {
            fraction: 1e-6,
            peak: 0.0,
        },
    );
    let steps = sim.run(MAX_STEPS, &mut observers)?;
    Ok((steps, observers.0.into_inner().rows))
}

fn main() {
    common::cli::main_with("custom_observer", options, run);
}

/// Where the CSV goes.
struct Options {
    out: std::path::PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        out: "out/custom_observer".into(),
    };
    let mut args = common::cli::Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--out" => o.out = args.value(&flag)?.into(),
            other => {
                return Err(common::cli::unknown(
                    other,
                    "usage: custom_observer [--out DIR]",
                ));
            }
        }
    }
    Ok(o)
}

fn run(o: &Options) -> Result<(), DemError> {
    std::fs::create_dir_all(&o.out)?;
    let path = o.out.join("energy.csv");
    let file = std::io::BufWriter::new(std::fs::File::create(&path)?);
    let (steps, rows) = settle(file, 500)?;
    println!(
        "at rest after {steps} steps ({:.2} s); {rows} rows of energy written to {}",
        steps as f64 * DT,
        path.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pack_comes_to_rest_and_the_series_is_written() {
        let mut csv = Vec::new();
        let (steps, rows) = settle(&mut csv, 500).unwrap();
        assert!(steps < MAX_STEPS, "stopped by the rest test");
        assert_eq!(steps % 100, 0, "the rest test runs every 100 steps");
        assert_eq!(rows as u64, steps / 500);
        let text = String::from_utf8(csv).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time_s,kinetic_J,balance_J");
        assert_eq!(lines.len(), rows + 1);
        let last: Vec<f64> = lines[rows].split(',').map(|x| x.parse().unwrap()).collect();
        assert!((last[0] - (rows * 500) as f64 * DT).abs() < 1e-9);
        assert!(last[1] >= 0.0);
    }

    /// A writer that refuses everything after its first `room` bytes.
    struct Full {
        room: usize,
    }

    impl Write for Full {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if buf.len() > self.room {
                return Err(std::io::Error::other("disk full"));
            }
            self.room -= buf.len();
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_failing_writer_fails_the_run_with_its_error() {
        let err = settle(Full { room: 200 }, 10).unwrap_err();
        assert!(
            matches!(err, DemError::Io(ref e) if e.to_string() == "disk full"),
            "{err}"
        );
    }
}
