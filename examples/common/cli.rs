//! Command-line handling shared by the examples.

use dem_core::DemError;
use dem_core::mesh::Specimen;

/// The example's arguments after the program name, read flag by flag.
pub struct Args {
    rest: std::iter::Skip<std::env::Args>,
}

impl Args {
    /// The arguments of this process.
    pub fn new() -> Self {
        Self {
            rest: std::env::args().skip(1),
        }
    }

    /// The next flag, if any.
    pub fn flag(&mut self) -> Option<String> {
        self.rest.next()
    }

    /// The value after `flag`.
    pub fn value(&mut self, flag: &str) -> Result<String, String> {
        self.rest.next().ok_or(format!("{flag} needs a value"))
    }

    /// The value after `flag`, parsed.
    pub fn parse<T: std::str::FromStr>(&mut self, flag: &str) -> Result<T, String>
    where
        T::Err: std::fmt::Display,
    {
        self.value(flag)?
            .parse()
            .map_err(|e| format!("{flag}: {e}"))
    }

    /// The value after `flag`: a positive, finite number.
    pub fn positive(&mut self, flag: &str) -> Result<f64, String> {
        let v: f64 = self.parse(flag)?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{flag} must be positive, got {v}"))
        }
    }

    /// The value after `flag`: a non-negative, finite number.
    pub fn non_negative(&mut self, flag: &str) -> Result<f64, String> {
        let v: f64 = self.parse(flag)?;
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(format!("{flag} must be non-negative, got {v}"))
        }
    }
}

/// The error for a flag the example does not know, or the usage line for `--help`.
pub fn unknown(flag: &str, usage: &str) -> String {
    match flag {
        "--help" | "-h" => usage.to_owned(),
        other => format!("unknown argument {other} (try --help)"),
    }
}

/// The options reader of an example that takes none: any argument is an error, `--help`
/// prints `usage`.
pub fn no_options(usage: &'static str) -> impl FnOnce() -> Result<(), String> {
    move || match Args::new().flag() {
        None => Ok(()),
        Some(flag) => Err(unknown(&flag, usage)),
    }
}

/// Runs an example: its options from `options` (on bad arguments: the message and exit
/// code 2), then `run` (on failure: the error after `name`, exit code 1).
pub fn main_with<O>(
    name: &str,
    options: impl FnOnce() -> Result<O, String>,
    run: impl FnOnce(&O) -> Result<(), DemError>,
) {
    let o = match options() {
        Ok(o) => o,
        Err(msg) => {
            eprintln!("{msg}");
            std::process::exit(2);
        }
    };
    if let Err(e) = run(&o) {
        eprintln!("{name}: {e}");
        std::process::exit(1);
    }
}

/// The particles of the named group of `specimen`.
pub fn group(specimen: &Specimen, name: &str) -> Result<Vec<u32>, DemError> {
    Ok(specimen.require_group(name)?.to_vec())
}
