//! # dem-io: files of the polygonal DEM workspace
//!
//! ## Overview
//! The files of a run, so that the library crates stay free of I/O:
//!
//! * **Checkpoints**: the whole state of a [`Simulation`] in a versioned, checksummed
//!   binary file, written atomically, read back through the checks of
//!   [`Simulation::from_checkpoint`]. A run stopped at step k and resumed from its file
//!   gives the same bits at step n as a run that never stopped. `dem-core` makes the state
//!   a serializable [`Checkpoint`]; this crate owns the file ([`save_checkpoint`],
//!   [`load_checkpoint`]; the layout below).
//! * **VTK XML for ParaView** ([`vtk`]): particles as polygons, bonds and walls as lines,
//!   with their fields, a `.vtu` file each per frame and a `.pvd` series that ParaView
//!   opens as one time series; as functions ([`vtk::write_particles`], …) and as the
//!   observer [`VtkSeries`].
//! * **CSV time series** ([`timeseries`]): the energy ledger, the walls' positions and
//!   forces, the counts of contacts and bonds, a row every n steps, the columns named
//!   with their units; the observer [`CsvSeries`].
//!
//! The observers write at the steps that are multiples of their interval, counted from
//! the start of the run, and can continue the files of a run resumed from a checkpoint
//! ([`VtkSeries::continuing`], [`CsvSeries::continuing`]): a stopped and resumed run
//! leaves the same files as one that never stopped.
//!
//! ## When to use
//! Checkpoints: to stop a long run and resume it later (a job that hits its time limit, a
//! machine that is needed back), to keep the state of a run at a moment worth returning
//! to (the specimen settled under its confining pressure, before loading), or to branch a
//! run from a saved state (in memory, [`Simulation`] is `Clone` for that). VTK: to look
//! at a run. CSV: to plot and analyse it.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), CoulombSpring::new(1e6, 0.3).unwrap());
//! let hex = ConvexPolygon::regular(6, 0.005).unwrap();
//! let mut sim = Simulation::builder(law)
//!     .particles((0..3).map(|k| Particle::new(hex.clone(),
//!         Pose::from_position(DVec2::new(0.0, 0.006 + 0.011 * k as f64)), 2500.0)))
//!     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .dt(1e-6)
//!     .build()
//!     .unwrap();
//! sim.run(500, &mut ()).unwrap();
//!
//! let path = std::env::temp_dir().join(format!("dem-io-crate-doc-{}.ckpt", std::process::id()));
//! dem_io::save_checkpoint(&path, &sim).unwrap();
//! // Later, perhaps in another process: the types are named, as they were built.
//! let mut resumed: Simulation<Composite<FengOwen, CoulombSpring>> =
//!     dem_io::load_checkpoint(&path).unwrap();
//! # std::fs::remove_file(&path).unwrap();
//!
//! sim.run(500, &mut ()).unwrap();
//! resumed.run(500, &mut ()).unwrap();
//! assert_eq!(resumed.step_count(), 1000);
//! assert_eq!(resumed.position(2).to_array(), sim.position(2).to_array());
//! assert_eq!(resumed.energy(), sim.energy());
//! ```
//!
//! ## The checkpoint file
//! | bytes | content |
//! | --- | --- |
//! | 8 | the magic number [`MAGIC`], `DEM-CKPT` |
//! | 4 | the format version, little-endian ([`FORMAT_VERSION`]) |
//! | 8 | the length L of the body, little-endian |
//! | L | the body: the type names of the contact law, the cohesion model and the integrator (`std::any::type_name`), then the [`Checkpoint`], both in postcard |
//! | 4 | CRC-32 (IEEE) of everything before it, little-endian |
//!
//! postcard is compact (varint lengths and tags, floats as their eight bytes, so every bit
//! comes back), maintained, and needs no schema file; bincode, the usual alternative, is
//! discontinued. The version comes first and in a fixed layout, so that a later version
//! can change everything after it and still be told apart. The type names make loading
//! into other laws a clear [`CheckpointError::WrongTypes`] rather than a misread state;
//! they are what the compiler prints for the types, so a checkpoint is meant to be
//! resumed by a program built from the same source with the same compiler.
//!
//! Reading checks, in order: the magic number ([`CheckpointError::NotACheckpoint`]), the
//! version ([`CheckpointError::UnsupportedVersion`]), the length
//! ([`CheckpointError::Truncated`]), the checksum ([`CheckpointError::Corrupt`]), the types
//! ([`CheckpointError::WrongTypes`]), the payload's encoding ([`CheckpointError::Corrupt`])
//! and the state itself ([`CheckpointError::Invalid`], with the [`DemError`] that names
//! what is wrong). A damaged file never loads silently, and never panics.
//!
//! ## Writing a checkpoint
//! [`save_checkpoint`] writes a temporary file in the same directory, flushes it to disk
//! (`fsync`), renames it over the target and flushes the directory: a crash leaves either
//! the old file or the new one, never half of one. [`to_bytes`] and [`from_bytes`] do the
//! same in memory, for a caller with storage of its own.

mod atomic;
mod error;
pub mod timeseries;
pub mod vtk;

/// The Rust code of the new user's guide (`docs/guide.md`), compiled as doctests so that it
/// stays true.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/guide.md")]
pub struct UserGuide;

use std::path::Path;

use dem_core::cohesion::CohesionModel;
use dem_core::contact::ContactLaw;
use dem_core::integrate::Integrator;
use dem_core::{Checkpoint, DemError, Simulation};
use serde::Serialize;
use serde::de::DeserializeOwned;

pub use error::OutputError;
pub use timeseries::{CsvSeries, Row};
pub use vtk::{Reference, VtkSeries};

/// The first eight bytes of every checkpoint file.
///
/// ```
/// assert_eq!(&dem_io::MAGIC, b"DEM-CKPT");
/// ```
pub const MAGIC: [u8; 8] = *b"DEM-CKPT";

/// The version of the checkpoint format this build writes and reads. It changes whenever
/// the layout of the file or of the saved state changes (2: the energy ledger keeps the
/// last step's dashpot and driver powers for the trapezoid rule; 3: removed particles,
/// the ledger's `removed` energy and the guard's choice for particles that leave;
/// external loads and numerical damping, with their ledger terms and powers; the contact
/// events of the last step).
///
/// ```
/// assert_eq!(dem_io::FORMAT_VERSION, 3);
/// ```
pub const FORMAT_VERSION: u32 = 3;

/// Bytes before the body: magic, version, body length.
const PREAMBLE: usize = 8 + 4 + 8;
/// Bytes after the body: the checksum.
const TRAILER: usize = 4;

/// What can go wrong when a checkpoint is written or read.
///
/// ```
/// use dem_io::CheckpointError;
/// let e = dem_io::inspect(b"not a checkpoint at all").unwrap_err();
/// assert!(matches!(e, CheckpointError::NotACheckpoint));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The file could not be read or written.
    #[error("checkpoint file: {0}")]
    Io(#[from] std::io::Error),
    /// The file does not start with [`MAGIC`]: it is not a checkpoint.
    #[error("not a checkpoint: the file does not start with the magic number `DEM-CKPT`")]
    NotACheckpoint,
    /// The file is a checkpoint of another format version.
    #[error(
        "checkpoint format version {found} is not supported: this build reads version \
         {supported}"
    )]
    UnsupportedVersion {
        /// The version in the file.
        found: u32,
        /// The version this build reads.
        supported: u32,
    },
    /// The file holds a simulation of other types (contact law, cohesion model,
    /// integrator) than it is loaded as.
    #[error("the checkpoint holds a simulation of types ({found}), loaded as ({expected})")]
    WrongTypes {
        /// The types it is loaded as.
        expected: String,
        /// The types in the file.
        found: String,
    },
    /// The file ends before its header says it does.
    #[error("the checkpoint is truncated: {found} bytes of {expected}")]
    Truncated {
        /// The length the header announces (at least the header's own when it is cut).
        expected: u64,
        /// The length found.
        found: u64,
    },
    /// The file is damaged: its checksum does not match, it has bytes past its end, or
    /// its payload does not decode.
    #[error("the checkpoint is damaged: {0}")]
    Corrupt(String),
    /// The file is intact but its state fails the checks of
    /// [`Simulation::from_checkpoint`].
    #[error("the checkpoint's state is invalid: {0}")]
    Invalid(#[from] DemError),
    /// The state could not be encoded.
    #[error("the state could not be encoded: {0}")]
    Encode(String),
}

/// What a checkpoint's header says, read without loading the state: to decide which
/// types to load it as (a runner that offers several laws), or to report on a file.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// let info = dem_io::inspect(&dem_io::to_bytes(&sim).unwrap()).unwrap();
/// assert_eq!(info.version, dem_io::FORMAT_VERSION);
/// assert!(info.types[0].contains("FengOwen"));
/// assert!(info.types[2].ends_with("GearPc5"));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckpointInfo {
    /// The format version.
    pub version: u32,
    /// The type names of the contact law, the cohesion model and the integrator.
    pub types: [String; 3],
}

/// The type names of a simulation's contact law, cohesion model and integrator.
fn type_names<C, B, I>() -> [String; 3] {
    [
        std::any::type_name::<C>().to_owned(),
        std::any::type_name::<B>().to_owned(),
        std::any::type_name::<I>().to_owned(),
    ]
}

/// The checkpoint file of `sim` as bytes (see the [crate docs](crate#the-checkpoint-file) for the
/// layout).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// let bytes = dem_io::to_bytes(&sim).unwrap();
/// assert_eq!(&bytes[..8], b"DEM-CKPT");
/// ```
pub fn to_bytes<C, B, I>(sim: &Simulation<C, B, I>) -> Result<Vec<u8>, CheckpointError>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator,
    Checkpoint<C, B, I>: Serialize,
{
    let encode = |e: postcard::Error| CheckpointError::Encode(e.to_string());
    let mut out = Vec::new();
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&[0; 8]);
    let out = postcard::to_extend(&type_names::<C, B, I>(), out).map_err(encode)?;
    let mut out = postcard::to_extend(&sim.to_checkpoint(), out).map_err(encode)?;
    let body = (out.len() - PREAMBLE) as u64;
    out[12..PREAMBLE].copy_from_slice(&body.to_le_bytes());
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// Reads a checkpoint's header and checks the file's integrity (magic, version, length,
/// checksum), without decoding the state.
///
/// ```
/// use dem_io::CheckpointError;
/// assert!(matches!(dem_io::inspect(b"DEM-CK"), Err(CheckpointError::Truncated { .. })));
/// ```
pub fn inspect(bytes: &[u8]) -> Result<CheckpointInfo, CheckpointError> {
    let (info, _) = open(bytes)?;
    Ok(info)
}

/// Checks the integrity of `bytes` and splits them into the header and the payload.
fn open(bytes: &[u8]) -> Result<(CheckpointInfo, &[u8]), CheckpointError> {
    let found = bytes.len() as u64;
    if bytes.len() < MAGIC.len() {
        return Err(if MAGIC.starts_with(bytes) {
            CheckpointError::Truncated {
                expected: PREAMBLE as u64,
                found,
            }
        } else {
            CheckpointError::NotACheckpoint
        });
    }
    if bytes[..8] != MAGIC {
        return Err(CheckpointError::NotACheckpoint);
    }
    if bytes.len() < PREAMBLE {
        return Err(CheckpointError::Truncated {
            expected: PREAMBLE as u64,
            found,
        });
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("four bytes"));
    if version != FORMAT_VERSION {
        return Err(CheckpointError::UnsupportedVersion {
            found: version,
            supported: FORMAT_VERSION,
        });
    }
    let body = u64::from_le_bytes(bytes[12..PREAMBLE].try_into().expect("eight bytes"));
    let expected = body.saturating_add((PREAMBLE + TRAILER) as u64);
    if found < expected {
        return Err(CheckpointError::Truncated { expected, found });
    }
    if found > expected {
        return Err(CheckpointError::Corrupt(format!(
            "{} bytes past the end its header announces",
            found - expected
        )));
    }
    let end = bytes.len() - TRAILER;
    let stored = u32::from_le_bytes(bytes[end..].try_into().expect("four bytes"));
    let computed = crc32fast::hash(&bytes[..end]);
    if stored != computed {
        return Err(CheckpointError::Corrupt(format!(
            "checksum {computed:08x} does not match the stored {stored:08x}"
        )));
    }
    let (types, payload) = postcard::take_from_bytes::<[String; 3]>(&bytes[PREAMBLE..end])
        .map_err(|e| CheckpointError::Corrupt(format!("the type names do not decode: {e}")))?;
    Ok((CheckpointInfo { version, types }, payload))
}

/// The simulation saved in the checkpoint file `bytes`, checked (see the
/// [crate docs](crate#the-checkpoint-file) for the checks and their errors).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -1.0))
///     .dt(1e-5).build().unwrap();
/// sim.run(10, &mut ()).unwrap();
/// let bytes = dem_io::to_bytes(&sim).unwrap();
/// let back: Simulation<Composite<FengOwen, Frictionless>> = dem_io::from_bytes(&bytes).unwrap();
/// assert_eq!(back.velocity(0), sim.velocity(0));
/// // The wrong laws are named.
/// let wrong = dem_io::from_bytes::<Composite<TillemansHerrmann, Frictionless>, NoCohesion, GearPc5>(&bytes);
/// assert!(matches!(wrong, Err(dem_io::CheckpointError::WrongTypes { .. })));
/// ```
pub fn from_bytes<C, B, I>(bytes: &[u8]) -> Result<Simulation<C, B, I>, CheckpointError>
where
    C: ContactLaw,
    B: CohesionModel,
    I: Integrator,
    Checkpoint<C, B, I>: DeserializeOwned,
{
    let (info, payload) = open(bytes)?;
    let expected = type_names::<C, B, I>();
    if info.types != expected {
        return Err(CheckpointError::WrongTypes {
            expected: expected.join(", "),
            found: info.types.join(", "),
        });
    }
    let (checkpoint, rest) = postcard::take_from_bytes::<Checkpoint<C, B, I>>(payload)
        .map_err(|e| CheckpointError::Corrupt(format!("the state does not decode: {e}")))?;
    if !rest.is_empty() {
        return Err(CheckpointError::Corrupt(format!(
            "{} bytes after the state",
            rest.len()
        )));
    }
    Ok(Simulation::from_checkpoint(checkpoint)?)
}

/// Saves `sim` to the checkpoint file `path`, atomically: a temporary file in the same
/// directory is written, flushed to disk and renamed over `path`, so that `path` holds
/// either its old content or the whole new checkpoint, whatever happens meanwhile.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// let path = std::env::temp_dir().join(format!("dem-io-save-doc-{}.ckpt", std::process::id()));
/// dem_io::save_checkpoint(&path, &sim).unwrap();
/// dem_io::save_checkpoint(&path, &sim).unwrap(); // replaces it
/// assert_eq!(std::fs::read(&path).unwrap(), dem_io::to_bytes(&sim).unwrap());
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn save_checkpoint<C, B, I>(
    path: impl AsRef<Path>,
    sim: &Simulation<C, B, I>,
) -> Result<(), CheckpointError>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator,
    Checkpoint<C, B, I>: Serialize,
{
    let bytes = to_bytes(sim)?;
    atomic::write_atomically(path.as_ref(), &bytes)?;
    Ok(())
}

/// Loads the simulation saved in the checkpoint file `path` as a
/// `Simulation<C, B, I>`: every check of [`from_bytes`] applies.
///
/// ```
/// use dem_core::prelude::*;
/// let missing = std::env::temp_dir().join("dem-io-no-such-checkpoint.ckpt");
/// let err = dem_io::load_checkpoint::<Composite<FengOwen, Frictionless>, NoCohesion, GearPc5>(&missing);
/// assert!(matches!(err, Err(dem_io::CheckpointError::Io(_))));
/// ```
pub fn load_checkpoint<C, B, I>(
    path: impl AsRef<Path>,
) -> Result<Simulation<C, B, I>, CheckpointError>
where
    C: ContactLaw,
    B: CohesionModel,
    I: Integrator,
    Checkpoint<C, B, I>: DeserializeOwned,
{
    from_bytes(&std::fs::read(path)?)
}
