//! Linked-cell neighbour search with a Verlet skin.
//!
//! # Overview
//!
//! [`NeighbourList`] finds the *candidate pairs* of a set of particles: every pair whose
//! bounding circles come closer than a margin, the *skin*. Each particle is described only by
//! its centre and its bounding radius `r` (the radius of a circle about the centre that
//! contains the whole polygon; it does not change when the particle rotates). A pair `[i, j]`
//! (`i < j`) is a candidate when
//!
//! ```text
//! |c_i − c_j| < r_i + r_j + skin            (evaluated as `c_i.distance(c_j) < r_i + r_j + skin`)
//! ```
//!
//! at the last rebuild. The contact pass then runs the exact polygon–polygon overlap test on
//! the candidates only. The list is rebuilt lazily: [`NeighbourList::update`] rebuilds only
//! when some particle has moved more than `skin / 2` since the last rebuild, so in a dense,
//! slowly deforming pack one rebuild serves many time steps (Section 3 of Schneider,
//! D'Addetta & Ramm; the linked-cell method of Allen & Tildesley, ref. \[1\] there).
//!
//! **Why `skin / 2` is enough.** A pair that is *not* listed had `|c_i − c_j| ≥ r_i + r_j +
//! skin` at the rebuild. If neither particle has since moved more than `skin / 2`, the
//! distance can have shrunk by at most `skin / 2 + skin / 2 = skin` (the worst case is two
//! particles moving straight at each other), so still `|c_i − c_j| ≥ r_i + r_j`: the bounding
//! circles do not overlap and neither can the polygons. Hence, until the next rebuild, every
//! pair that can touch is in [`NeighbourList::pairs`]. A bounding radius that has *grown* since
//! the rebuild eats into the same margin, so [`NeighbourList::update`] counts the growth of a
//! radius as displacement of that particle (a shrinking radius is harmless).
//!
//! # When to use
//!
//! Once per time step, after the integrator's predictor has moved the particles and before
//! the contact pass. Choose the skin as a compromise: a larger skin lists more pairs that do
//! not touch (more work in every contact pass), a smaller one rebuilds more often. A skin of
//! a few percent to ~20 % of the mean particle diameter is typical; the number of steps per
//! rebuild is about `skin / (2 · v_max · Δt)`. If the caller also tracks walls or other
//! objects against the same reference positions, [`NeighbourList::max_displacement`] gives the
//! largest displacement since the last rebuild.
//!
//! # Basic usage
//!
//! ```
//! use dem_contact::neighbour::NeighbourList;
//! use glam::DVec2;
//!
//! # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
//! // Three particles on a line: 0 and 1 are close, 2 is far away.
//! let mut centres = vec![DVec2::new(0.0, 0.0), DVec2::new(1.05, 0.0), DVec2::new(5.0, 0.0)];
//! let radii = [0.5, 0.5, 0.5];
//!
//! let mut list = NeighbourList::new(0.1)?;
//! assert!(list.update(&centres, &radii)?); // first call: builds the list
//! assert_eq!(list.pairs(), &[[0, 1]]);
//!
//! // Small moves (≤ skin/2 each) keep the list: no rebuild, and the pair (0, 1) that now
//! // overlaps is already listed.
//! centres[0].x += 0.04;
//! centres[1].x -= 0.04;
//! assert!(!list.update(&centres, &radii)?);
//! assert_eq!(list.pairs(), &[[0, 1]]);
//!
//! // A larger move triggers a rebuild.
//! centres[2].x = 1.0;
//! assert!(list.update(&centres, &radii)?);
//! assert_eq!(list.pairs(), &[[0, 1], [0, 2], [1, 2]]);
//! assert_eq!(list.rebuild_count(), 2);
//! # Ok(())
//! # }
//! ```
//!
//! # Wide size spreads
//!
//! With one grid ([`Levels::Single`], the default of [`NeighbourList::new`]) the cell size is
//! set by the *largest* particle, `h ≥ 2·r_max + skin`, so that every candidate pair lies in
//! the same or adjacent cells. A cell of that size holds up to about `(d_max / d_min)²` of the
//! smallest particles, and each particle looks at every particle of up to 3 × 3 cells, so
//! **the cost per particle grows with `(d_max / d_min)²`**. For narrow gradings (Voronoi
//! tessellations, `d_max / d_min` up to ~3) this is cheap. For wide gradings it is not: at
//! `d_max / d_min = 100` a single small particle may test ~10⁴ others.
//!
//! The remedy, which the paper adopts (Section 3, "a multilevel approach on the basis of a
//! spatial-based linked cell algorithm", detailed in D'Addetta's thesis, ref. \[7\] there), is
//! one grid per size class. [`Levels::Multi`] implements it: particles are split into classes
//! whose radii differ by at most a factor `ratio` (`r_max/ratio^(k+1) < r ≤ r_max/ratio^k`
//! for class `k`, all smaller particles in the last class), each class gets its own grid sized
//! for its own largest particle, and each particle searches, in every grid, the cells within
//! `r_i + r_max,level + skin` of its centre. A cell then holds at most about `ratio²`
//! particles of its class; a small particle looks at up to 3 × 3 cells of each coarser grid,
//! and a large particle sweeps the fine cells under its search box, which in a pack hold
//! mostly its real neighbours (the boxes of large particles overlap little, so all of them
//! together sweep each fine cell a bounded number of times). A rebuild costs
//! O(N · levels · ratio²) instead of O(N · (d_max / d_min)²). The price is a few
//! nanoseconds per particle and grid searched, so for narrow gradings [`Levels::Single`] is
//! slightly faster; with the same skin both give the same pairs, bit for bit.
//!
//! ```
//! use dem_contact::neighbour::{Levels, NeighbourList};
//! use glam::DVec2;
//!
//! # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
//! let mut list = NeighbourList::with_levels(0.01, Levels::Multi { ratio: 2.0, max_levels: 8 })?;
//! let centres = [DVec2::ZERO, DVec2::new(1.015, 0.0), DVec2::new(1.04, 0.0)];
//! let radii = [1.0, 0.01, 0.01]; // a boulder and two grains of sand
//! list.rebuild(&centres, &radii)?;
//! assert_eq!(list.level_count(), 2);
//! assert_eq!(list.pairs(), &[[0, 1], [1, 2]]);
//! # Ok(())
//! # }
//! ```
//!
//! # Cost and memory
//!
//! A rebuild is O(N) for a bounded size spread (bounded per class with [`Levels::Multi`]):
//! one pass to find each level's bounding box, a counting sort of the particles into the
//! cells (a CSR layout: `cell_start`, `cell_particles`), and one pass that collects, for each
//! particle `i`, the `j > i` of the nearby cells and sorts that short run, so the pairs come
//! out in lexicographic order without a global sort. The grid covers the bounding box of the
//! particles at each rebuild; its number of cells is capped at
//! [`MAX_CELLS_PER_PARTICLE`] `· N + ` [`EXTRA_CELLS`] per level by growing the cell size, so a
//! particle that flies far away cannot blow up the memory (it only makes the cells coarser).
//! All buffers are kept between rebuilds: once they have grown to their working size, neither
//! [`NeighbourList::update`] nor [`NeighbourList::rebuild`] allocates.
//!
//! The list is an exact function of its input: the same centres, radii and skin give the same
//! pairs, bit for bit, whatever the grid, the levels or the history of the list.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::InvalidValue;

/// The owner named in the list's [`InvalidValue`]s.
const OWNER: &str = "NeighbourList";

/// Cells allowed per particle of a level (plus [`EXTRA_CELLS`]) before the cell size grows.
///
/// A dense pack with cells of one particle diameter needs about one cell per particle; a
/// dilute gas needs more. The cap only matters when the particles' bounding box is much
/// larger than the particles, e.g. when one particle has flown far away.
pub const MAX_CELLS_PER_PARTICLE: usize = 4;

/// Cells allowed per level on top of [`MAX_CELLS_PER_PARTICLE`]` · N`.
pub const EXTRA_CELLS: usize = 16;

/// Largest number of size classes [`Levels::Multi`] accepts.
pub const MAX_LEVELS: usize = 32;

/// Errors of the neighbour search. Each names the bad parameter and its value.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum NeighbourError {
    /// The skin is not a positive finite number (`skin`), or a size-class ratio of
    /// [`Levels::Multi`] is not a finite number greater than 1 (`ratio`).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The number of levels of [`Levels::Multi`] is not in `1..=MAX_LEVELS`.
    #[error("max_levels must be between 1 and {MAX_LEVELS}, got {value}")]
    InvalidMaxLevels {
        /// The number of levels given.
        value: usize,
    },
    /// The slices of centres and radii have different lengths.
    #[error("radii has {radii} entries but centres has {centres}")]
    LengthMismatch {
        /// Length of the centres slice.
        centres: usize,
        /// Length of the radii slice.
        radii: usize,
    },
    /// More particles than `u32` indices can address.
    #[error("{count} particles exceed the u32 index range of the pair list")]
    TooManyParticles {
        /// The number of particles given.
        count: usize,
    },
    /// The centre of a particle is not finite.
    #[error("centre of particle {index} is not finite: {value}")]
    InvalidCentre {
        /// Index of the particle.
        index: usize,
        /// Its centre.
        value: DVec2,
    },
    /// The bounding radius of a particle is negative or not finite.
    #[error("bounding radius of particle {index} must be finite and non-negative, got {value}")]
    InvalidRadius {
        /// Index of the particle.
        index: usize,
        /// Its radius.
        value: f64,
    },
}

/// How the particles are split into grids by size. See the [module docs](self#wide-size-spreads).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Levels {
    /// One grid, its cells sized for the largest particle. Best for narrow gradings; the cost
    /// per particle grows with `(d_max / d_min)²`.
    Single,
    /// One grid per size class. Class `k` holds the particles with
    /// `r_max / ratio^(k+1) < r ≤ r_max / ratio^k` (`r_max` the largest radius of the set);
    /// the last class (`k = max_levels − 1`) also takes every smaller particle (including
    /// radius 0). Empty classes get no grid.
    Multi {
        /// Size ratio between consecutive classes, finite and `> 1` (2 to 4 is a good start).
        ratio: f64,
        /// Largest number of classes, `1..=`[`MAX_LEVELS`].
        max_levels: usize,
    },
}

/// One uniform grid of the linked-cell search (one per level).
#[derive(Debug, Clone, Default)]
struct Grid {
    /// Number of particles binned in this grid.
    count: usize,
    /// Largest bounding radius of its particles.
    r_max: f64,
    /// Lower corner of the particles' bounding box: the corner of cell (0, 0).
    origin: DVec2,
    /// Edge length of a cell (`f64::INFINITY` for the fallback 1 × 1 grid).
    cell_size: f64,
    /// Cells along x.
    nx: usize,
    /// Cells along y.
    ny: usize,
    /// CSR offsets: the particles of cell `c` are `cell_particles[cell_start[c]..cell_start[c + 1]]`.
    cell_start: Vec<u32>,
    /// Particle indices, grouped by cell, ascending within each cell.
    cell_particles: Vec<u32>,
}

impl Grid {
    /// Sets the shape of the grid for `count` particles whose centres lie in `[lo, hi]` and
    /// whose largest radius is `r_max`; clears the bins.
    fn configure(&mut self, count: usize, lo: DVec2, hi: DVec2, r_max: f64, skin: f64) {
        self.count = count;
        self.r_max = r_max;
        self.origin = lo;
        let cap = MAX_CELLS_PER_PARTICLE
            .saturating_mul(count)
            .saturating_add(EXTRA_CELLS);
        let (h, nx, ny) = grid_shape(hi - lo, 2.0 * r_max + skin, cap);
        self.cell_size = h;
        self.nx = nx;
        self.ny = ny;
        self.cell_start.clear();
        self.cell_start.resize(nx * ny + 1, 0);
        self.cell_particles.clear();
        self.cell_particles.resize(count, 0);
    }

    /// Cell column of abscissa `x`, clamped to the grid.
    #[inline]
    fn column(&self, x: f64) -> usize {
        cell_coord(x, self.origin.x, self.cell_size, self.nx)
    }

    /// Cell row of ordinate `y`, clamped to the grid.
    #[inline]
    fn row(&self, y: f64) -> usize {
        cell_coord(y, self.origin.y, self.cell_size, self.ny)
    }

    /// Linear index of the cell holding `p`.
    #[inline]
    fn cell_of(&self, p: DVec2) -> usize {
        self.row(p.y) * self.nx + self.column(p.x)
    }
}

/// Index along one axis of the cell holding coordinate `x`, clamped to `0..n`.
///
/// Monotone in `x` (rounded subtraction and division are monotone), which is what makes the
/// search exact: a centre inside a search interval lands in a cell inside the interval's cells.
#[inline]
fn cell_coord(x: f64, origin: f64, h: f64, n: usize) -> usize {
    if n <= 1 {
        return 0;
    }
    let t = (x - origin) / h;
    if t >= (n - 1) as f64 {
        n - 1
    } else if t > 0.0 {
        // Truncation equals floor for positive t.
        t as usize
    } else {
        0
    }
}

/// Cell size and cell counts for a bounding box of size `extent`: cells of size `h0` if that
/// needs at most `cap` cells, else the smallest (up to rounding) larger size that does.
///
/// Falls back to a single cell of infinite size when the extent is not representable (centres
/// near `±f64::MAX`) or `h0` overflowed: still exact, just slow.
fn grid_shape(extent: DVec2, h0: f64, cap: usize) -> (f64, usize, usize) {
    const FALLBACK: (f64, usize, usize) = (f64::INFINITY, 1, 1);
    if !(extent.is_finite() && h0.is_finite()) {
        return FALLBACK;
    }
    let cap_f = cap as f64;
    let cells = |h: f64| ((extent.x / h).floor() + 1.0, (extent.y / h).floor() + 1.0);
    let (fx, fy) = cells(h0);
    if fx * fy <= cap_f {
        return (h0, fx as usize, fy as usize);
    }
    // Smallest h with (a/h + 1)(b/h + 1) ≤ cap: u = 1/h solves a·b·u² + (a + b)·u − (cap − 1) = 0;
    // the root is written in the form without cancellation (it also covers a·b = 0).
    let (a, b) = (extent.x, extent.y);
    let c = cap_f - 1.0;
    let u = 2.0 * c / ((a + b) + ((a + b) * (a + b) + 4.0 * a * b * c).sqrt());
    let mut h = (1.0 / u).max(h0) * (1.0 + 1e-9);
    for _ in 0..64 {
        let (fx, fy) = cells(h);
        if fx * fy <= cap_f {
            return (h, fx as usize, fy as usize);
        }
        h *= 2.0;
    }
    FALLBACK
}

/// Per-class statistics gathered before the grids are shaped.
#[derive(Debug, Clone, Copy)]
struct ClassStats {
    count: usize,
    lo: DVec2,
    hi: DVec2,
    r_max: f64,
}

impl ClassStats {
    const EMPTY: Self = Self {
        count: 0,
        lo: DVec2::INFINITY,
        hi: DVec2::NEG_INFINITY,
        r_max: 0.0,
    };
}

/// Linked-cell neighbour list with a Verlet skin. See the [module docs](self).
///
/// # Example
///
/// ```
/// use dem_contact::neighbour::NeighbourList;
/// use glam::DVec2;
///
/// # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
/// let centres = [DVec2::new(0.0, 0.0), DVec2::new(0.0, 2.05), DVec2::new(3.0, 0.0)];
/// let radii = [1.0, 1.0, 1.0];
/// let mut list = NeighbourList::new(0.1)?;
/// list.update(&centres, &radii)?;
/// for &[i, j] in list.pairs() {
///     // run the exact overlap test of particles i and j here
///     assert!(i < j);
/// }
/// assert_eq!(list.pairs(), &[[0, 1]]);
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone)]
pub struct NeighbourList {
    skin: f64,
    levels: Levels,
    built: bool,
    rebuild_count: u64,
    /// Centres at the last rebuild.
    ref_centres: Vec<DVec2>,
    /// Radii at the last rebuild.
    ref_radii: Vec<f64>,
    pairs: Vec<[u32; 2]>,
    /// Grids; only the first `active` are in use (the rest keep their buffers for later).
    grids: Vec<Grid>,
    active: usize,
    /// Grid of each particle (index into `grids`).
    particle_grid: Vec<u8>,
    /// Cell of each particle in its grid.
    particle_cell: Vec<u32>,
    /// Scratch: the partners `j > i` of the current particle `i`.
    row: Vec<u32>,
}

/// What a [`NeighbourList`] is saved as: its settings, its rebuild count and the centres and
/// radii of its last rebuild. The grids and the pairs are an exact function of these (see
/// the [module docs](self)), so loading rebuilds them: the loaded list has the same pairs,
/// bit for bit, and rebuilds at the same steps as the saved one.
#[derive(Serialize)]
struct ListRef<'a> {
    skin: f64,
    levels: Levels,
    built: bool,
    rebuild_count: u64,
    ref_centres: &'a [DVec2],
    ref_radii: &'a [f64],
}

/// The owned form of [`ListRef`], read back.
#[derive(Deserialize)]
struct ListData {
    skin: f64,
    levels: Levels,
    built: bool,
    rebuild_count: u64,
    ref_centres: Vec<DVec2>,
    ref_radii: Vec<f64>,
}

/// Saves the settings, the rebuild count and the reference centres and radii (not the
/// grids, which loading rebuilds).
///
/// ```
/// use dem_contact::neighbour::NeighbourList;
/// use glam::DVec2;
/// let mut list = NeighbourList::new(0.1).unwrap();
/// list.rebuild(&[DVec2::ZERO, DVec2::X, DVec2::new(5.0, 0.0)], &[0.5; 3]).unwrap();
/// let json = serde_json::to_string(&list).unwrap();
/// let back: NeighbourList = serde_json::from_str(&json).unwrap();
/// assert_eq!(back.pairs(), list.pairs());
/// assert_eq!(back.rebuild_count(), 1);
/// ```
impl Serialize for NeighbourList {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ListRef {
            skin: self.skin,
            levels: self.levels,
            built: self.built,
            rebuild_count: self.rebuild_count,
            ref_centres: &self.ref_centres,
            ref_radii: &self.ref_radii,
        }
        .serialize(serializer)
    }
}

/// Reads a saved list through the checks of [`NeighbourList::with_levels`] and
/// [`NeighbourList::rebuild`], and rebuilds its grids and pairs.
///
/// ```
/// use dem_contact::neighbour::NeighbourList;
/// let bad = r#"{"skin":-1.0,"levels":"Single","built":false,"rebuild_count":0,
///              "ref_centres":[],"ref_radii":[]}"#;
/// assert!(serde_json::from_str::<NeighbourList>(bad).is_err());
/// ```
impl<'de> Deserialize<'de> for NeighbourList {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let data = ListData::deserialize(deserializer)?;
        let mut list = Self::with_levels(data.skin, data.levels).map_err(D::Error::custom)?;
        if data.built {
            list.rebuild(&data.ref_centres, &data.ref_radii)
                .map_err(D::Error::custom)?;
        } else if !data.ref_centres.is_empty() || !data.ref_radii.is_empty() {
            return Err(D::Error::custom(
                "a neighbour list never built has no reference centres",
            ));
        }
        list.rebuild_count = data.rebuild_count;
        Ok(list)
    }
}

impl NeighbourList {
    /// A list with one grid ([`Levels::Single`]) and the given skin.
    ///
    /// # Errors
    /// [`NeighbourError::Invalid`] unless `skin` is positive and finite.
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::{NeighbourError, NeighbourList};
    ///
    /// assert_eq!(NeighbourList::new(0.05).unwrap().skin(), 0.05);
    /// let err = NeighbourList::new(0.0).unwrap_err();
    /// assert!(matches!(err, NeighbourError::Invalid(e) if e.name == "skin" && e.value == 0.0));
    /// ```
    pub fn new(skin: f64) -> Result<Self, NeighbourError> {
        Self::with_levels(skin, Levels::Single)
    }

    /// A list with the given skin and splitting into size classes.
    ///
    /// # Errors
    /// [`NeighbourError::Invalid`] unless `skin` is positive and finite, or unless the
    /// ratio of [`Levels::Multi`] is finite
    /// and `> 1`; [`NeighbourError::InvalidMaxLevels`] unless its `max_levels` is in
    /// `1..=`[`MAX_LEVELS`].
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::{Levels, NeighbourError, NeighbourList};
    ///
    /// let list = NeighbourList::with_levels(0.05, Levels::Multi { ratio: 2.0, max_levels: 6 });
    /// assert!(list.is_ok());
    /// let bad = NeighbourList::with_levels(0.05, Levels::Multi { ratio: 1.0, max_levels: 6 });
    /// assert!(matches!(bad.unwrap_err(), NeighbourError::Invalid(e) if e.name == "ratio"));
    /// ```
    pub fn with_levels(skin: f64, levels: Levels) -> Result<Self, NeighbourError> {
        InvalidValue::positive(OWNER, "skin", skin)?;
        if let Levels::Multi { ratio, max_levels } = levels {
            InvalidValue::require(
                OWNER,
                "ratio",
                ratio,
                ratio > 1.0,
                "must be finite and greater than 1",
            )?;
            if !(1..=MAX_LEVELS).contains(&max_levels) {
                return Err(NeighbourError::InvalidMaxLevels { value: max_levels });
            }
        }
        Ok(Self {
            skin,
            levels,
            built: false,
            rebuild_count: 0,
            ref_centres: Vec::new(),
            ref_radii: Vec::new(),
            pairs: Vec::new(),
            grids: Vec::new(),
            active: 0,
            particle_grid: Vec::new(),
            particle_cell: Vec::new(),
            row: Vec::new(),
        })
    }

    /// The skin: the margin added to `r_i + r_j` when listing candidates.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// How the particles are split into grids by size.
    pub fn levels(&self) -> Levels {
        self.levels
    }

    /// Rebuilds the candidate list if this is the first call, if the number of particles
    /// changed, or if some particle moved more than `skin / 2` since the last rebuild (a
    /// bounding radius that grew since then counts its growth as displacement). Returns
    /// whether it rebuilt.
    ///
    /// The inputs are checked on every call; on error the list is left unchanged.
    ///
    /// # Errors
    /// [`NeighbourError::LengthMismatch`] if `radii.len() != centres.len()`;
    /// [`NeighbourError::TooManyParticles`] beyond `u32::MAX` particles;
    /// [`NeighbourError::InvalidCentre`] for a non-finite centre and
    /// [`NeighbourError::InvalidRadius`] for a negative or non-finite radius, naming the first
    /// bad particle.
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::NeighbourList;
    /// use glam::DVec2;
    ///
    /// # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
    /// let mut centres = vec![DVec2::ZERO, DVec2::new(3.0, 0.0)];
    /// let radii = [1.0, 1.0];
    /// let mut list = NeighbourList::new(0.2)?;
    /// assert!(list.update(&centres, &radii)?);
    /// centres[1].x -= 0.09; // less than skin/2
    /// assert!(!list.update(&centres, &radii)?);
    /// centres[1].x -= 0.02; // now 0.11 > skin/2 from where it was at the rebuild
    /// assert!(list.update(&centres, &radii)?);
    /// # Ok(())
    /// # }
    /// ```
    pub fn update(&mut self, centres: &[DVec2], radii: &[f64]) -> Result<bool, NeighbourError> {
        validate(centres, radii)?;
        if self.needs_rebuild(centres, radii) {
            self.build(centres, radii);
            Ok(true)
        } else {
            Ok(false)
        }
    }

    /// Rebuilds the candidate list unconditionally.
    ///
    /// # Errors
    /// As [`NeighbourList::update`]; on error the list is left unchanged.
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::NeighbourList;
    /// use glam::DVec2;
    ///
    /// # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
    /// let mut list = NeighbourList::new(0.1)?;
    /// list.rebuild(&[DVec2::ZERO, DVec2::X], &[0.5, 0.5])?;
    /// assert_eq!(list.pairs(), &[[0, 1]]);
    /// assert_eq!(list.rebuild_count(), 1);
    /// # Ok(())
    /// # }
    /// ```
    pub fn rebuild(&mut self, centres: &[DVec2], radii: &[f64]) -> Result<(), NeighbourError> {
        validate(centres, radii)?;
        self.build(centres, radii);
        Ok(())
    }

    /// Candidate pairs `[i, j]`, `i < j`, sorted lexicographically without duplicates: every
    /// pair with `c_i.distance(c_j) < r_i + r_j + skin` at the last rebuild, and no other.
    /// Until the next rebuild that [`NeighbourList::update`] would trigger, every pair whose
    /// bounding circles overlap is among them. Empty before the first rebuild.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// Largest displacement `|c_i − c_i(rebuild)|` of any particle since the last rebuild, for
    /// callers that also track walls or other objects against the same reference positions.
    ///
    /// Returns `f64::INFINITY` (so that a caller comparing it with a threshold rebuilds) before
    /// the first rebuild, when `centres.len()` differs from the number of particles at the
    /// last rebuild, or when a displacement is not a number.
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::NeighbourList;
    /// use glam::DVec2;
    ///
    /// # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
    /// let mut list = NeighbourList::new(0.1)?;
    /// assert_eq!(list.max_displacement(&[DVec2::ZERO]), f64::INFINITY);
    /// list.rebuild(&[DVec2::ZERO, DVec2::X], &[0.5, 0.5])?;
    /// assert_eq!(list.max_displacement(&[DVec2::new(0.0, 0.03), DVec2::X]), 0.03);
    /// # Ok(())
    /// # }
    /// ```
    pub fn max_displacement(&self, centres: &[DVec2]) -> f64 {
        if !self.built || centres.len() != self.ref_centres.len() {
            return f64::INFINITY;
        }
        let mut max = 0.0_f64;
        for (c, c0) in centres.iter().zip(&self.ref_centres) {
            let d = c.distance(*c0);
            if d.is_nan() {
                return f64::INFINITY;
            }
            max = max.max(d);
        }
        max
    }

    /// The centres and radii of the last rebuild (empty before the first): the references
    /// the displacements are measured from. Rebuilding from them gives the same pairs; from
    /// them less some particles, the same pairs less those particles' (the pairs are an
    /// exact function of each pair's centres and radii).
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::NeighbourList;
    /// use glam::DVec2;
    ///
    /// # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
    /// let mut list = NeighbourList::new(0.1)?;
    /// list.rebuild(&[DVec2::ZERO, DVec2::X], &[0.5, 0.5])?;
    /// let (centres, radii) = list.reference();
    /// assert_eq!((centres, radii), (&[DVec2::ZERO, DVec2::X][..], &[0.5, 0.5][..]));
    /// # Ok(())
    /// # }
    /// ```
    pub fn reference(&self) -> (&[DVec2], &[f64]) {
        (&self.ref_centres, &self.ref_radii)
    }

    /// Number of rebuilds so far.
    pub fn rebuild_count(&self) -> u64 {
        self.rebuild_count
    }

    /// Whether the list has been built at least once.
    pub fn is_built(&self) -> bool {
        self.built
    }

    /// Number of particles at the last rebuild (0 before the first).
    pub fn particle_count(&self) -> usize {
        self.ref_centres.len()
    }

    /// Total number of grid cells, over all levels, of the last rebuild. Bounded by
    /// `level_count() · (`[`MAX_CELLS_PER_PARTICLE`]` · N + `[`EXTRA_CELLS`]`)` whatever the
    /// particles' spread.
    ///
    /// # Example
    /// ```
    /// use dem_contact::neighbour::NeighbourList;
    /// use glam::DVec2;
    ///
    /// # fn main() -> Result<(), dem_contact::neighbour::NeighbourError> {
    /// let mut list = NeighbourList::new(0.1)?;
    /// // Two particles a million diameters apart: the cells grow instead of their number.
    /// list.rebuild(&[DVec2::ZERO, DVec2::new(1e6, 1e6)], &[0.5, 0.5])?;
    /// assert!(list.cell_count() <= 4 * 2 + 16);
    /// # Ok(())
    /// # }
    /// ```
    pub fn cell_count(&self) -> usize {
        self.grids[..self.active].iter().map(|g| g.nx * g.ny).sum()
    }

    /// Number of grids (non-empty size classes) of the last rebuild: 1 with
    /// [`Levels::Single`], up to `max_levels` with [`Levels::Multi`], 0 before the first
    /// rebuild or for an empty particle set.
    pub fn level_count(&self) -> usize {
        self.active
    }

    /// Whether some particle has consumed more than half the skin since the last rebuild.
    /// Inputs are validated.
    fn needs_rebuild(&self, centres: &[DVec2], radii: &[f64]) -> bool {
        if !self.built || centres.len() != self.ref_centres.len() {
            return true;
        }
        let half = 0.5 * self.skin;
        centres
            .iter()
            .zip(&self.ref_centres)
            .zip(radii.iter().zip(&self.ref_radii))
            .any(|((c, c0), (r, r0))| c.distance(*c0) + (r - r0).max(0.0) > half)
    }

    /// The rebuild proper. Inputs are validated (finite, same length, fit in `u32`).
    fn build(&mut self, centres: &[DVec2], radii: &[f64]) {
        self.ref_centres.clear();
        self.ref_centres.extend_from_slice(centres);
        self.ref_radii.clear();
        self.ref_radii.extend_from_slice(radii);
        self.pairs.clear();
        self.built = true;
        self.rebuild_count += 1;
        self.active = 0;
        if centres.is_empty() {
            return;
        }
        let (stats, classes) = self.classify(centres, radii);
        self.shape_grids(&stats[..classes]);
        self.bin(centres);
        self.collect_pairs(centres, radii);
    }

    /// Phase 1 of a rebuild: the size class of each particle (into `particle_grid`), and
    /// per class the count, bounding box and largest radius. Returns the statistics and
    /// the number of classes.
    fn classify(&mut self, centres: &[DVec2], radii: &[f64]) -> ([ClassStats; MAX_LEVELS], usize) {
        self.particle_grid.clear();
        self.particle_grid.resize(centres.len(), 0);
        let mut stats = [ClassStats::EMPTY; MAX_LEVELS];
        let classes = match self.levels {
            Levels::Single => {
                let s = &mut stats[0];
                for (&c, &r) in centres.iter().zip(radii) {
                    s.lo = s.lo.min(c);
                    s.hi = s.hi.max(c);
                    s.r_max = s.r_max.max(r);
                }
                s.count = centres.len();
                1
            }
            Levels::Multi { ratio, max_levels } => {
                let r_max = radii.iter().fold(0.0_f64, |m, &r| m.max(r));
                // bounds[m] = r_max / ratio^m; class k holds bounds[k+1] < r ≤ bounds[k].
                // Rounding of the bounds only moves a particle to a neighbouring class, which
                // changes the cost, never the result.
                let last = max_levels - 1;
                let mut bounds = [0.0_f64; MAX_LEVELS];
                bounds[0] = r_max;
                for m in 1..max_levels {
                    bounds[m] = bounds[m - 1] / ratio;
                }
                for ((&c, &r), class) in centres.iter().zip(radii).zip(&mut self.particle_grid) {
                    let mut k = 0;
                    while k < last && r <= bounds[k + 1] {
                        k += 1;
                    }
                    *class = k as u8;
                    let s = &mut stats[k];
                    s.count += 1;
                    s.lo = s.lo.min(c);
                    s.hi = s.hi.max(c);
                    s.r_max = s.r_max.max(r);
                }
                max_levels
            }
        };
        (stats, classes)
    }

    /// Phase 2 of a rebuild: one grid per non-empty class of `stats`, coarse to fine; maps
    /// each particle's class in `particle_grid` to its grid.
    fn shape_grids(&mut self, stats: &[ClassStats]) {
        let mut grid_of_class = [0_u8; MAX_LEVELS];
        for (k, s) in stats.iter().enumerate() {
            if s.count == 0 {
                continue;
            }
            if self.active == self.grids.len() {
                self.grids.push(Grid::default());
            }
            self.grids[self.active].configure(s.count, s.lo, s.hi, s.r_max, self.skin);
            grid_of_class[k] = self.active as u8;
            self.active += 1;
        }
        for g in &mut self.particle_grid {
            *g = grid_of_class[*g as usize];
        }
    }

    /// Phase 3 of a rebuild: counting sort of the particles into the cells of their grids
    /// (CSR). Filling in ascending particle order keeps each cell's particles ascending.
    fn bin(&mut self, centres: &[DVec2]) {
        self.particle_cell.clear();
        self.particle_cell.resize(centres.len(), 0);
        for ((&c, &g), cell) in centres
            .iter()
            .zip(&self.particle_grid)
            .zip(&mut self.particle_cell)
        {
            let grid = &mut self.grids[g as usize];
            let k = grid.cell_of(c);
            *cell = k as u32;
            grid.cell_start[k + 1] += 1;
        }
        for grid in &mut self.grids[..self.active] {
            for k in 1..grid.cell_start.len() {
                grid.cell_start[k] += grid.cell_start[k - 1];
            }
        }
        // cell_start[k] serves as the write cursor of cell k, ending at the start of k + 1 ...
        for (i, (&g, &k)) in self
            .particle_grid
            .iter()
            .zip(&self.particle_cell)
            .enumerate()
        {
            let grid = &mut self.grids[g as usize];
            let slot = &mut grid.cell_start[k as usize];
            grid.cell_particles[*slot as usize] = i as u32;
            *slot += 1;
        }
        // ... so shifting the offsets right by one restores the starts.
        for grid in &mut self.grids[..self.active] {
            let cells = grid.cell_start.len() - 1;
            grid.cell_start.copy_within(..cells, 1);
            grid.cell_start[0] = 0;
        }
    }

    /// Phase 4 of a rebuild: the pairs. For each i, the partners j > i within reach in
    /// every grid, sorted.
    fn collect_pairs(&mut self, centres: &[DVec2], radii: &[f64]) {
        let skin = self.skin;
        let grids = &self.grids[..self.active];
        for (i, (&ci, &ri)) in centres.iter().zip(radii).enumerate() {
            self.row.clear();
            for grid in grids {
                // Every partner j of this grid has |c_i − c_j| < r_i + r_j + skin ≤ reach,
                // hence each coordinate of c_j lies within reach of c_i's.
                let reach = ri + grid.r_max + skin;
                let (x0, x1) = (grid.column(ci.x - reach), grid.column(ci.x + reach));
                let (y0, y1) = (grid.row(ci.y - reach), grid.row(ci.y + reach));
                for y in y0..=y1 {
                    // Cells x0..=x1 of row y are consecutive, so their particles form one slice.
                    let first = grid.cell_start[y * grid.nx + x0] as usize;
                    let end = grid.cell_start[y * grid.nx + x1 + 1] as usize;
                    for &j in &grid.cell_particles[first..end] {
                        let ju = j as usize;
                        if ju > i && ci.distance(centres[ju]) < ri + radii[ju] + skin {
                            self.row.push(j);
                        }
                    }
                }
            }
            self.row.sort_unstable();
            let i = i as u32;
            self.pairs.extend(self.row.iter().map(|&j| [i, j]));
        }
    }
}

/// Checks lengths, count and finiteness; names the first bad particle.
fn validate(centres: &[DVec2], radii: &[f64]) -> Result<(), NeighbourError> {
    if centres.len() != radii.len() {
        return Err(NeighbourError::LengthMismatch {
            centres: centres.len(),
            radii: radii.len(),
        });
    }
    if centres.len() > u32::MAX as usize {
        return Err(NeighbourError::TooManyParticles {
            count: centres.len(),
        });
    }
    for (index, (&c, &r)) in centres.iter().zip(radii).enumerate() {
        if !c.is_finite() {
            return Err(NeighbourError::InvalidCentre { index, value: c });
        }
        if !(r.is_finite() && r >= 0.0) {
            return Err(NeighbourError::InvalidRadius { index, value: r });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_coord_clamps_and_is_monotone() {
        assert_eq!(cell_coord(-5.0, 0.0, 1.0, 4), 0);
        assert_eq!(cell_coord(0.5, 0.0, 1.0, 4), 0);
        assert_eq!(cell_coord(1.0, 0.0, 1.0, 4), 1);
        assert_eq!(cell_coord(3.5, 0.0, 1.0, 4), 3);
        assert_eq!(cell_coord(f64::INFINITY, 0.0, 1.0, 4), 3);
        assert_eq!(cell_coord(f64::NEG_INFINITY, 0.0, 1.0, 4), 0);
        assert_eq!(cell_coord(7.0, 0.0, f64::INFINITY, 1), 0);
    }

    #[test]
    fn grid_shape_respects_cap() {
        let (h, nx, ny) = grid_shape(DVec2::new(10.0, 10.0), 1.0, 1000);
        assert_eq!((h, nx, ny), (1.0, 11, 11));
        let (h, nx, ny) = grid_shape(DVec2::new(1e6, 1e6), 1.0, 100);
        assert!(nx * ny <= 100 && h > 1.0, "{h} {nx} {ny}");
        assert!(nx * ny >= 64, "cap not used well: {nx} × {ny}");
        let (_, nx, ny) = grid_shape(DVec2::new(0.0, 1e9), 1.0, 100);
        assert!(nx == 1 && (90..=100).contains(&ny), "{nx} {ny}");
        assert_eq!(grid_shape(DVec2::new(f64::INFINITY, 0.0), 1.0, 100).1, 1);
    }
}
