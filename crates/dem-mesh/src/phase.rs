//! Phase maps of concrete (Section 6.2.3): aggregate, matrix and the bond between them.

use std::collections::HashMap;

use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::MeshError;
use crate::outline::Outline;
use crate::specimen::Specimen;
use dem_geom::InvalidValue;

/// The owner named in this module's [`InvalidValue`]s.
const OWNER: &str = "AggregatePlacement";

/// The most aggregates one placement may ask for.
///
/// ```
/// use dem_mesh::{AggregatePlacement, Grading, MeshError, Outline, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
/// let sand = Grading::Uniform { min_diameter: 1e-4, max_diameter: 2e-4 };
/// let err = AggregatePlacement::new(sand, 0.5, 1).unwrap().place(&o).unwrap_err();
/// assert!(matches!(err, MeshError::Invalid(e) if e.name == "diameter"));
/// ```
pub const MAX_AGGREGATES: usize = 1_000_000;

/// One size class of a grading: aggregates of one diameter taking a fraction of the total
/// aggregate area.
///
/// ```
/// use dem_mesh::SizeClass;
/// let c = SizeClass { diameter: 0.008, fraction: 0.5 };
/// assert_eq!(c.diameter, 0.008);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SizeClass {
    /// The aggregates' diameter.
    pub diameter: f64,
    /// The share of the total aggregate area in this class (the shares are normalised).
    pub fraction: f64,
}

/// The size distribution of the aggregates.
///
/// ```
/// use dem_mesh::{Grading, SizeClass};
/// let sieve = Grading::Classes(vec![
///     SizeClass { diameter: 0.016, fraction: 0.5 },
///     SizeClass { diameter: 0.008, fraction: 0.3 },
///     SizeClass { diameter: 0.004, fraction: 0.2 },
/// ]);
/// let uniform = Grading::Uniform { min_diameter: 0.004, max_diameter: 0.016 };
/// assert_ne!(sieve, uniform);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Grading {
    /// Discrete classes `(diameter, share of the aggregate area)`, like a sieve analysis.
    /// Each class gets its share of the target area, rounded to whole aggregates (the
    /// rounding is carried from the larger classes to the smaller ones).
    Classes(Vec<SizeClass>),
    /// Diameters drawn uniformly in `[min_diameter, max_diameter]` until the target area
    /// is reached; the last one is sized to hit the target exactly when that size lies in
    /// the range.
    Uniform {
        /// The smallest diameter.
        min_diameter: f64,
        /// The largest diameter.
        max_diameter: f64,
    },
}

/// A circular aggregate.
///
/// ```
/// use dem_mesh::{Aggregate, glam::DVec2};
/// let a = Aggregate { centre: DVec2::ZERO, diameter: 2.0 };
/// assert!((a.area() - std::f64::consts::PI).abs() < 1e-15);
/// assert!(a.contains(DVec2::new(0.5, 0.5)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aggregate {
    /// The centre.
    pub centre: DVec2,
    /// The diameter.
    pub diameter: f64,
}

impl Aggregate {
    /// The area π d²/4.
    ///
    /// ```
    /// # use dem_mesh::{Aggregate, glam::DVec2};
    /// assert_eq!(Aggregate { centre: DVec2::ZERO, diameter: 0.0 }.area(), 0.0);
    /// ```
    pub fn area(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.diameter * self.diameter
    }

    /// Whether `p` lies strictly inside the circle.
    ///
    /// ```
    /// # use dem_mesh::{Aggregate, glam::DVec2};
    /// let a = Aggregate { centre: DVec2::ZERO, diameter: 2.0 };
    /// assert!(!a.contains(DVec2::new(1.0, 0.0)));
    /// ```
    pub fn contains(&self, p: DVec2) -> bool {
        (p - self.centre).length() < 0.5 * self.diameter
    }
}

/// Random sequential placement of non-overlapping circular aggregates in an outline.
///
/// The diameters of the [`Grading`] are generated for a total area of
/// `target_fraction × outline area` and placed largest first: each aggregate tries up to
/// `max_attempts` uniformly random centres and takes the first at which it lies wholly in
/// the outline and at least `min_gap` from every aggregate placed before (`min_gap` of the
/// order of the lattice spacing keeps particles of different aggregates from sharing an
/// edge). One that finds no place is skipped and counted in
/// [`AggregateLayout::unplaced`]. Seeded (ChaCha8): the same inputs give the same layout on
/// every machine.
///
/// ```
/// use dem_mesh::{AggregatePlacement, Grading, Outline, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::splat(0.1)).unwrap();
/// let p = AggregatePlacement::new(
///     Grading::Uniform { min_diameter: 0.006, max_diameter: 0.016 }, 0.4, 3).unwrap();
/// let layout = p.place(&o).unwrap();
/// assert_eq!(layout.unplaced, 0);
/// // Within half the smallest aggregate's area of the target.
/// let half_smallest = 0.5 * std::f64::consts::FRAC_PI_4 * 0.006f64.powi(2) / o.area();
/// assert!((layout.reached_fraction - 0.4).abs() <= half_smallest);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AggregatePlacement {
    /// The size distribution.
    pub grading: Grading,
    /// The aggregate area fraction aimed at, in (0, 1).
    pub target_fraction: f64,
    /// The smallest distance between two aggregates' circles (not negative).
    pub min_gap: f64,
    /// Random centres tried per aggregate (at least 1).
    pub max_attempts: u32,
    /// The seed of the ChaCha8 stream.
    pub seed: u64,
}

/// The aggregates placed by [`AggregatePlacement::place`] and how close they came to the
/// target.
///
/// ```
/// use dem_mesh::{AggregatePlacement, Grading, Outline, SizeClass, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::splat(0.1)).unwrap();
/// let g = Grading::Classes(vec![SizeClass { diameter: 0.01, fraction: 1.0 }]);
/// let l = AggregatePlacement::new(g, 0.2, 1).unwrap().place(&o).unwrap();
/// assert_eq!(l.aggregates.len(), 25); // 0.2 · 0.01 m² / (π/4 · 1e-4 m²) = 25.5 → 25
/// assert!(l.reached_fraction < l.target_fraction);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AggregateLayout {
    /// The aggregates, in placement order (largest first).
    pub aggregates: Vec<Aggregate>,
    /// The fraction aimed at.
    pub target_fraction: f64,
    /// The summed area of the placed circles over the outline's area.
    pub reached_fraction: f64,
    /// Aggregates that found no place.
    pub unplaced: usize,
}

impl AggregatePlacement {
    /// A validated placement with `min_gap = 0` and 10 000 attempts per aggregate.
    ///
    /// ```
    /// use dem_mesh::{AggregatePlacement, Grading};
    /// let g = Grading::Uniform { min_diameter: 0.004, max_diameter: 0.002 };
    /// assert!(AggregatePlacement::new(g, 0.3, 1).is_err());
    /// ```
    pub fn new(grading: Grading, target_fraction: f64, seed: u64) -> Result<Self, MeshError> {
        let p = Self {
            grading,
            target_fraction,
            min_gap: 0.0,
            max_attempts: 10_000,
            seed,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the parameters (also done by [`place`](Self::place)).
    ///
    /// ```
    /// use dem_mesh::{AggregatePlacement, Grading};
    /// let mut p = AggregatePlacement::new(
    ///     Grading::Uniform { min_diameter: 0.004, max_diameter: 0.01 }, 0.3, 1).unwrap();
    /// p.target_fraction = 1.2;
    /// assert!(p.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), MeshError> {
        let f = self.target_fraction;
        InvalidValue::require(
            OWNER,
            "target_fraction",
            f,
            f > 0.0 && f < 1.0,
            "must lie in (0, 1)",
        )?;
        InvalidValue::non_negative(OWNER, "min_gap", self.min_gap)?;
        if self.max_attempts == 0 {
            return Err(MeshError::InvalidCount {
                name: "max_attempts",
                value: 0,
                reason: "must be at least 1",
            });
        }
        match &self.grading {
            Grading::Classes(classes) => {
                if classes.is_empty() {
                    return Err(MeshError::InvalidCount {
                        name: "classes",
                        value: 0,
                        reason: "a grading needs at least one size class",
                    });
                }
                let mut sum = 0.0;
                for c in classes {
                    InvalidValue::positive(OWNER, "diameter", c.diameter)?;
                    InvalidValue::non_negative(OWNER, "fraction", c.fraction)?;
                    sum += c.fraction;
                }
                InvalidValue::require(
                    OWNER,
                    "fraction",
                    sum,
                    sum > 0.0,
                    "the shares must sum to a positive, finite value",
                )?;
            }
            Grading::Uniform {
                min_diameter,
                max_diameter,
            } => {
                InvalidValue::positive(OWNER, "min_diameter", *min_diameter)?;
                InvalidValue::positive(OWNER, "max_diameter", *max_diameter)?;
                if max_diameter < min_diameter {
                    return Err(MeshError::from(InvalidValue::new(
                        OWNER,
                        "max_diameter",
                        *max_diameter,
                        "must not be smaller than `min_diameter`",
                    )));
                }
            }
        }
        Ok(())
    }

    /// The diameters to place, largest first.
    fn diameters(&self, target_area: f64, rng: &mut ChaCha8Rng) -> Result<Vec<f64>, MeshError> {
        let too_many = |d: f64| {
            MeshError::from(InvalidValue::new(
                OWNER,
                "diameter",
                d,
                "asks for more than MAX_AGGREGATES aggregates",
            ))
        };
        let circle = |d: f64| std::f64::consts::FRAC_PI_4 * d * d;
        let mut out = Vec::new();
        match &self.grading {
            Grading::Classes(classes) => {
                let mut sorted = classes.clone();
                sorted.sort_by(|a, b| b.diameter.total_cmp(&a.diameter));
                let total: f64 = sorted.iter().map(|c| c.fraction).sum();
                let (mut aimed, mut placed) = (0.0, 0.0);
                for c in &sorted {
                    aimed += target_area * c.fraction / total;
                    let a = circle(c.diameter);
                    let n = ((aimed - placed) / a).round().max(0.0);
                    if n + out.len() as f64 > MAX_AGGREGATES as f64 {
                        return Err(too_many(c.diameter));
                    }
                    out.extend(std::iter::repeat_n(c.diameter, n as usize));
                    placed += n * a;
                }
            }
            Grading::Uniform {
                min_diameter,
                max_diameter,
            } => {
                let (lo, hi) = (*min_diameter, *max_diameter);
                if target_area / circle(lo) > MAX_AGGREGATES as f64 {
                    return Err(too_many(lo));
                }
                let mut sum = 0.0;
                loop {
                    let deficit = target_area - sum;
                    if deficit <= 0.0 {
                        break;
                    }
                    let u: f64 = rng.random();
                    let d = lo + (hi - lo) * u;
                    if circle(d) <= deficit {
                        out.push(d);
                        sum += circle(d);
                        continue;
                    }
                    let fill = (deficit / std::f64::consts::FRAC_PI_4).sqrt();
                    if fill >= lo {
                        out.push(fill);
                    } else if circle(lo) - deficit < deficit {
                        out.push(lo);
                    }
                    break;
                }
                out.sort_by(|a, b| b.total_cmp(a));
            }
        }
        Ok(out)
    }

    /// Places the aggregates in `outline`.
    ///
    /// ```
    /// use dem_mesh::{AggregatePlacement, Grading, Outline, glam::DVec2};
    /// let o = Outline::rectangle(DVec2::ZERO, DVec2::splat(0.05)).unwrap();
    /// let p = AggregatePlacement::new(
    ///     Grading::Uniform { min_diameter: 0.004, max_diameter: 0.008 }, 0.3, 9).unwrap();
    /// let l = p.place(&o).unwrap();
    /// for (i, a) in l.aggregates.iter().enumerate() {
    ///     assert!(o.distance_to_boundary(a.centre) >= 0.5 * a.diameter);
    ///     for b in &l.aggregates[i + 1..] {
    ///         assert!((a.centre - b.centre).length() >= 0.5 * (a.diameter + b.diameter));
    ///     }
    /// }
    /// ```
    pub fn place(&self, outline: &Outline) -> Result<AggregateLayout, MeshError> {
        self.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let area = outline.area();
        let diameters = self.diameters(self.target_fraction * area, &mut rng)?;
        let dmax = diameters.first().copied().unwrap_or(0.0);
        let cell = if dmax + self.min_gap > 0.0 {
            dmax + self.min_gap
        } else {
            1.0
        };
        let bbox = outline.aabb();
        let key = |p: DVec2| -> (i64, i64) {
            let q = (p - bbox.min) / cell;
            (q.x.floor() as i64, q.y.floor() as i64)
        };
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let mut placed: Vec<Aggregate> = Vec::with_capacity(diameters.len());
        let mut unplaced = 0;
        for &d in &diameters {
            let r = 0.5 * d;
            let room = bbox.extent() - DVec2::splat(d);
            if room.x < 0.0 || room.y < 0.0 {
                unplaced += 1;
                continue;
            }
            let mut done = false;
            for _ in 0..self.max_attempts {
                let u: f64 = rng.random();
                let v: f64 = rng.random();
                let c = bbox.min + DVec2::splat(r) + room * DVec2::new(u, v);
                if !outline.contains(c) || outline.distance_to_boundary(c) < r {
                    continue;
                }
                let (kx, ky) = key(c);
                let clash = (kx.saturating_sub(1)..=kx.saturating_add(1)).any(|ix| {
                    (ky.saturating_sub(1)..=ky.saturating_add(1)).any(|iy| {
                        grid.get(&(ix, iy)).is_some_and(|list| {
                            list.iter().any(|&k| {
                                let o = &placed[k];
                                (o.centre - c).length() < r + 0.5 * o.diameter + self.min_gap
                            })
                        })
                    })
                });
                if clash {
                    continue;
                }
                grid.entry((kx, ky)).or_default().push(placed.len());
                placed.push(Aggregate {
                    centre: c,
                    diameter: d,
                });
                done = true;
                break;
            }
            if !done {
                unplaced += 1;
            }
        }
        let reached = placed.iter().map(Aggregate::area).sum::<f64>() / area;
        Ok(AggregateLayout {
            aggregates: placed,
            target_fraction: self.target_fraction,
            reached_fraction: reached,
            unplaced,
        })
    }
}

/// The phase of a particle or of a shared edge (a bond) in a concrete microstructure.
///
/// ```
/// use dem_mesh::Phase;
/// assert_ne!(Phase::Matrix, Phase::Bond);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Phase {
    /// Cement matrix.
    Matrix,
    /// Aggregate (grain).
    Aggregate,
    /// The bond layer (interfacial transition zone) between an aggregate and its
    /// surroundings; only edges have this phase.
    Bond,
}

/// The phases of a specimen's particles and shared edges, from circular aggregates.
///
/// A particle is [`Phase::Aggregate`] if its centroid lies strictly inside an aggregate
/// circle, else [`Phase::Matrix`]. A shared edge is
/// * [`Phase::Aggregate`] between two particles of the **same** aggregate,
/// * [`Phase::Matrix`] between two matrix particles,
/// * [`Phase::Bond`] between an aggregate particle and a matrix particle, and also between
///   particles of two **different** aggregates (two grains are never glued together
///   with the grain's own strength; keep aggregates apart with
///   [`AggregatePlacement::min_gap`] if such edges are unwanted).
///
/// ```
/// use dem_mesh::{Aggregate, Outline, Phase, PhaseMap, RandomLattice, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::splat(0.1)).unwrap();
/// let s = RandomLattice::new(0.005, 1.0, 2).unwrap().build(&o).unwrap();
/// let grain = Aggregate { centre: DVec2::splat(0.05), diameter: 0.04 };
/// let map = PhaseMap::new(&s, &[grain]).unwrap();
/// for (e, phase) in s.adjacency().iter().zip(map.edge_phases()) {
///     let [i, j] = e.pair.map(|k| map.particle_phases()[k as usize]);
///     assert_eq!(*phase == Phase::Bond, i != j);
/// }
/// assert!(map.edge_count(Phase::Bond) > 0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseMap {
    particles: Vec<Phase>,
    aggregate_of: Vec<Option<u32>>,
    edges: Vec<Phase>,
}

impl PhaseMap {
    /// Assigns the phases of `specimen`'s particles and shared edges (in the order of
    /// [`Specimen::adjacency`]). Fails on an aggregate with a non-finite centre or a
    /// diameter that is not positive and finite.
    ///
    /// ```
    /// use dem_mesh::{Aggregate, PhaseMap, hexagon_packing, glam::DVec2};
    /// let s = hexagon_packing(1, 3, 1.0, 0.0).unwrap();
    /// let bad = Aggregate { centre: DVec2::ZERO, diameter: -1.0 };
    /// assert!(PhaseMap::new(&s, &[bad]).is_err());
    /// ```
    pub fn new(specimen: &Specimen, aggregates: &[Aggregate]) -> Result<Self, MeshError> {
        for a in aggregates {
            crate::error::finite_point("centre", a.centre)?;
            InvalidValue::positive("Aggregate", "diameter", a.diameter)?;
        }
        let dmax = aggregates.iter().map(|a| a.diameter).fold(0.0, f64::max);
        let cell = if dmax > 0.0 { dmax } else { 1.0 };
        let origin = specimen.outline().aabb().min;
        let key = |p: DVec2| -> (i64, i64) {
            let q = (p - origin) / cell;
            (q.x.floor() as i64, q.y.floor() as i64)
        };
        let mut grid: HashMap<(i64, i64), Vec<u32>> = HashMap::new();
        for (k, a) in aggregates.iter().enumerate() {
            grid.entry(key(a.centre)).or_default().push(k as u32);
        }
        let aggregate_of: Vec<Option<u32>> = specimen
            .cells()
            .iter()
            .map(|c| {
                let (kx, ky) = key(c.centroid);
                let mut found: Option<u32> = None;
                for ix in kx.saturating_sub(1)..=kx.saturating_add(1) {
                    for iy in ky.saturating_sub(1)..=ky.saturating_add(1) {
                        for &k in grid.get(&(ix, iy)).into_iter().flatten() {
                            if aggregates[k as usize].contains(c.centroid)
                                && found.is_none_or(|f| k < f)
                            {
                                found = Some(k);
                            }
                        }
                    }
                }
                found
            })
            .collect();
        let particles = aggregate_of
            .iter()
            .map(|a| {
                if a.is_some() {
                    Phase::Aggregate
                } else {
                    Phase::Matrix
                }
            })
            .collect();
        let edges = specimen
            .adjacency()
            .iter()
            .map(|e| {
                match (
                    aggregate_of[e.pair[0] as usize],
                    aggregate_of[e.pair[1] as usize],
                ) {
                    (None, None) => Phase::Matrix,
                    (Some(a), Some(b)) if a == b => Phase::Aggregate,
                    _ => Phase::Bond,
                }
            })
            .collect();
        Ok(Self {
            particles,
            aggregate_of,
            edges,
        })
    }

    /// The phase of every particle ([`Phase::Matrix`] or [`Phase::Aggregate`]).
    ///
    /// ```
    /// use dem_mesh::{PhaseMap, Phase, hexagon_packing};
    /// let s = hexagon_packing(1, 2, 1.0, 0.0).unwrap();
    /// let m = PhaseMap::new(&s, &[]).unwrap();
    /// assert_eq!(m.particle_phases(), &[Phase::Matrix, Phase::Matrix]);
    /// ```
    pub fn particle_phases(&self) -> &[Phase] {
        &self.particles
    }

    /// The phase of every shared edge, in the order of [`Specimen::adjacency`].
    ///
    /// ```
    /// use dem_mesh::{PhaseMap, Phase, hexagon_packing};
    /// let s = hexagon_packing(1, 2, 1.0, 0.0).unwrap();
    /// assert_eq!(PhaseMap::new(&s, &[]).unwrap().edge_phases(), &[Phase::Matrix]);
    /// ```
    pub fn edge_phases(&self) -> &[Phase] {
        &self.edges
    }

    /// The aggregate particle `i` belongs to (its index in the aggregate list), if any.
    ///
    /// ```
    /// use dem_mesh::{Aggregate, PhaseMap, hexagon_packing, glam::DVec2};
    /// let s = hexagon_packing(1, 2, 1.0, 0.0).unwrap();
    /// let a = Aggregate { centre: s.cells()[1].centroid, diameter: 0.5 };
    /// let m = PhaseMap::new(&s, &[a]).unwrap();
    /// assert_eq!((m.aggregate_of(0), m.aggregate_of(1)), (None, Some(0)));
    /// ```
    pub fn aggregate_of(&self, i: usize) -> Option<u32> {
        self.aggregate_of.get(i).copied().flatten()
    }

    /// The number of particles of `phase`.
    ///
    /// ```
    /// use dem_mesh::{PhaseMap, Phase, hexagon_packing};
    /// let s = hexagon_packing(2, 2, 1.0, 0.0).unwrap();
    /// assert_eq!(PhaseMap::new(&s, &[]).unwrap().particle_count(Phase::Matrix), 4);
    /// ```
    pub fn particle_count(&self, phase: Phase) -> usize {
        self.particles.iter().filter(|p| **p == phase).count()
    }

    /// The number of shared edges of `phase`.
    ///
    /// ```
    /// use dem_mesh::{PhaseMap, Phase, hexagon_packing};
    /// let s = hexagon_packing(2, 2, 1.0, 0.0).unwrap();
    /// assert_eq!(PhaseMap::new(&s, &[]).unwrap().edge_count(Phase::Bond), 0);
    /// ```
    pub fn edge_count(&self, phase: Phase) -> usize {
        self.edges.iter().filter(|p| **p == phase).count()
    }

    /// The area fraction of the aggregate particles in `specimen` (the map's specimen): the
    /// particle-level counterpart of [`AggregateLayout::reached_fraction`], which it
    /// approaches as the spacing shrinks against the aggregates.
    ///
    /// ```
    /// use dem_mesh::{PhaseMap, hexagon_packing};
    /// let s = hexagon_packing(2, 2, 1.0, 0.0).unwrap();
    /// assert_eq!(PhaseMap::new(&s, &[]).unwrap().aggregate_area_fraction(&s), 0.0);
    /// ```
    pub fn aggregate_area_fraction(&self, specimen: &Specimen) -> f64 {
        let total = specimen.total_area();
        let agg: f64 = specimen
            .cells()
            .iter()
            .zip(&self.particles)
            .filter(|(_, p)| **p == Phase::Aggregate)
            .map(|(c, _)| c.polygon.area())
            .sum();
        if total > 0.0 { agg / total } else { 0.0 }
    }
}
