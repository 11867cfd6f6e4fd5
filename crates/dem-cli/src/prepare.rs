//! From the scene as read to the library's checked values.
//!
//! Each number goes through the library's own checked constructor (`FengOwen::new`,
//! `BeamElasticity::new`, `RandomLattice::new`, …); its `InvalidValue { owner, name, value,
//! reason }` is reported under the scene key, so that a file can be mended from the
//! message alone. Everything is checked here, before anything is built or run.

use dem_core::cohesion::{
    BeamElasticity, BrittleBeam, BrittleBeamParameters, CohesionError, DamageBeam,
    DamageBeamParameters, InterfaceParameters, InterfaceSpec, SofteningInterface,
};
use dem_core::geom::{InvalidValue, MAX_VERTICES, WallError};
use dem_core::mesh::{HexagonLayout, HexagonPacking, MeshError, Outline, RandomLattice, Specimen};
use dem_core::prelude::*;
use dem_core::{BackgroundPlate, PlatePressure, Servo, ServoTarget, WallMotion};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::SceneError;
use crate::scene::*;

/// The normal law chosen.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Normal {
    FengOwen(FengOwen),
    TillemansHerrmann(TillemansHerrmann),
}

/// The tangential law chosen.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Tangential {
    Frictionless,
    CoulombSpring(CoulombSpring),
    ViscousCoulomb(ViscousCoulomb),
}

/// The cohesion model chosen.
#[derive(Clone, Debug)]
pub(crate) enum Cohesion {
    None,
    BrittleBeam(BrittleBeam),
    DamageBeam(DamageBeam),
    SofteningInterface(SofteningInterface),
}

/// How long to run.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Length {
    Steps(u64),
    Time(f64),
}

/// A scene with every value checked, ready to be built.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    pub particles: Vec<Particle>,
    /// The tessellation the particles come from (bonds are made from its adjacency).
    pub specimen: Option<Specimen>,
    /// Which specimen key was used (for messages).
    pub specimen_key: &'static str,
    pub walls: Vec<(Wall, WallMotion)>,
    pub motions: Vec<(Vec<u32>, Motion)>,
    pub plate: Option<BackgroundPlate>,
    pub gravity: DVec2,
    pub thickness: f64,
    pub normal: Normal,
    pub tangential: Tangential,
    pub cohesion: Cohesion,
    pub integrator: IntegratorSpec,
    /// `Some(dt)` for a given step, `None` for an estimate with `fraction`.
    pub dt: Option<f64>,
    pub fraction: f64,
    pub length: Length,
}

fn at(key: impl Into<String>) -> impl FnOnce(InvalidValue) -> SceneError {
    let key = key.into();
    move |e| SceneError::invalid(key, e)
}

/// `table.NAME` for the library's parameter `NAME`.
fn named(table: &'static str) -> impl FnOnce(InvalidValue) -> SceneError {
    move |e| SceneError::invalid(format!("{table}.{}", e.name), e)
}

fn cohesion_error(table: &'static str) -> impl FnOnce(CohesionError) -> SceneError {
    move |e| match e {
        CohesionError::Invalid(v) => named(table)(v),
        other => SceneError::value(table, None, other.to_string()),
    }
}

fn mesh_error(table: &'static str) -> impl FnOnce(MeshError) -> SceneError {
    move |e| match e {
        MeshError::Invalid(v) => named(table)(v),
        MeshError::InvalidCount {
            name,
            value,
            reason,
        } => SceneError::value(format!("{table}.{name}"), Some(value as f64), reason),
        other => SceneError::value(table, None, other.to_string()),
    }
}

fn vec2(v: [f64; 2]) -> DVec2 {
    DVec2::new(v[0], v[1])
}

/// Checks the whole scene and makes the library's values (the specimen last: it is the
/// only part that costs time).
pub(crate) fn prepare(s: &Scene) -> Result<Prepared, SceneError> {
    let gravity =
        InvalidValue::finite_vector("scene", "gravity", vec2(s.gravity)).map_err(at("gravity"))?;
    let m = &s.material;
    let density =
        InvalidValue::positive("material", "density", m.density).map_err(at("material.density"))?;
    let thickness = InvalidValue::positive("material", "thickness", m.thickness)
        .map_err(at("material.thickness"))?;
    let normal = normal(&s.contact.normal)?;
    let tangential = tangential(&s.contact.tangential)?;
    let cohesion = cohesion(&s.cohesion)?;
    let walls = s
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| wall(k, w, s.walls.len(), thickness))
        .collect::<Result<Vec<_>, _>>()?;
    let plate = s.plate.as_ref().map(plate).transpose()?;
    let (dt, fraction, length) = run(&s.run)?;
    if let Some(o) = &s.output {
        for (key, every) in [
            ("output.csv_every", o.csv_every),
            ("output.vtk_every", o.vtk_every),
            ("output.checkpoint_every", o.checkpoint_every),
        ] {
            if every == Some(0) {
                return Err(SceneError::value(key, Some(0.0), "must be at least 1"));
            }
        }
    }
    let (particles, specimen, specimen_key) = specimen(&s.specimen, density, thickness)?;
    if !matches!(cohesion, Cohesion::None) && specimen.is_none() {
        return Err(SceneError::value(
            "cohesion",
            None,
            format!(
                "bonds are made from the adjacency of a tessellated specimen \
                 (`specimen.random_lattice` or `specimen.hexagons`), not from `{specimen_key}`"
            ),
        ));
    }
    let motions = s
        .motion
        .iter()
        .enumerate()
        .map(|(k, g)| group_motion(k, g, specimen.as_ref(), specimen_key))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Prepared {
        particles,
        specimen,
        specimen_key,
        walls,
        motions,
        plate,
        gravity,
        thickness,
        normal,
        tangential,
        cohesion,
        integrator: s.run.integrator,
        dt,
        fraction,
        length,
    })
}

fn normal(n: &NormalSpec) -> Result<Normal, SceneError> {
    Ok(match *n {
        NormalSpec::FengOwen { stiffness, damping } => Normal::FengOwen(
            FengOwen::new(stiffness, damping).map_err(named("contact.normal.feng_owen"))?,
        ),
        NormalSpec::TillemansHerrmann { stiffness, damping } => Normal::TillemansHerrmann(
            TillemansHerrmann::new(stiffness, damping)
                .map_err(named("contact.normal.tillemans_herrmann"))?,
        ),
    })
}

fn tangential(t: &TangentialSpec) -> Result<Tangential, SceneError> {
    Ok(match *t {
        TangentialSpec::Frictionless => Tangential::Frictionless,
        TangentialSpec::CoulombSpring {
            stiffness,
            friction,
        } => Tangential::CoulombSpring(
            CoulombSpring::new(stiffness, friction)
                .map_err(named("contact.tangential.coulomb_spring"))?,
        ),
        TangentialSpec::ViscousCoulomb { friction, damping } => Tangential::ViscousCoulomb(
            ViscousCoulomb::new(friction, damping)
                .map_err(named("contact.tangential.viscous_coulomb"))?,
        ),
    })
}

/// E with G or ν: exactly one of them.
fn elasticity(
    table: &'static str,
    youngs_modulus: f64,
    shear_modulus: Option<f64>,
    poisson_ratio: Option<f64>,
) -> Result<BeamElasticity, SceneError> {
    match (shear_modulus, poisson_ratio) {
        (Some(g), None) => BeamElasticity::new(youngs_modulus, g),
        (None, Some(nu)) => BeamElasticity::from_poisson(youngs_modulus, nu),
        (None, None) => {
            return Err(SceneError::value(
                format!("{table}.shear_modulus"),
                None,
                "give `shear_modulus` or `poisson_ratio`",
            ));
        }
        (Some(_), Some(_)) => {
            return Err(SceneError::value(
                format!("{table}.poisson_ratio"),
                None,
                "give `shear_modulus` or `poisson_ratio`, not both",
            ));
        }
    }
    .map_err(cohesion_error(table))
}

fn cohesion(c: &CohesionSpec) -> Result<Cohesion, SceneError> {
    Ok(match *c {
        CohesionSpec::None => Cohesion::None,
        CohesionSpec::BrittleBeam {
            youngs_modulus,
            shear_modulus,
            poisson_ratio,
            max_strain,
            max_rotation,
        } => {
            const T: &str = "cohesion.brittle_beam";
            let e = elasticity(T, youngs_modulus, shear_modulus, poisson_ratio)?;
            Cohesion::BrittleBeam(BrittleBeam::new(
                BrittleBeamParameters::new(e, max_strain, max_rotation)
                    .map_err(cohesion_error(T))?,
            ))
        }
        CohesionSpec::DamageBeam {
            youngs_modulus,
            shear_modulus,
            poisson_ratio,
            damage_strain,
            failure_strain,
        } => {
            const T: &str = "cohesion.damage_beam";
            let e = elasticity(T, youngs_modulus, shear_modulus, poisson_ratio)?;
            Cohesion::DamageBeam(DamageBeam::new(
                DamageBeamParameters::new(e, damage_strain, failure_strain)
                    .map_err(cohesion_error(T))?,
            ))
        }
        CohesionSpec::SofteningInterface(ref k) => {
            const T: &str = "cohesion.softening_interface";
            let spec = InterfaceSpec {
                normal_stiffness: k.normal_stiffness,
                tangential_stiffness: k.tangential_stiffness,
                tensile_strength: k.tensile_strength,
                shear_strength: k.shear_strength,
                normal_fracture_energy: k.normal_fracture_energy,
                shear_fracture_energy: k.shear_fracture_energy,
                friction_angle: k.friction_angle,
                cutoff_angle: k.cutoff_angle,
                dilatancy_angle: k.dilatancy_angle,
            };
            let model =
                SofteningInterface::new(InterfaceParameters::new(spec).map_err(cohesion_error(T))?);
            Cohesion::SofteningInterface(match k.points {
                Some(n) => model.with_points(n).map_err(|e| match e {
                    CohesionError::Invalid(v) => SceneError::invalid(format!("{T}.points"), v),
                    other => {
                        SceneError::value(format!("{T}.points"), Some(n as f64), other.to_string())
                    }
                })?,
                None => model,
            })
        }
    })
}

fn wall_error(key: String) -> impl FnOnce(WallError) -> SceneError {
    move |e| {
        let key = match e {
            WallError::NonFinite { name, .. } => format!("{key}.{name}"),
            WallError::ZeroNormal => format!("{key}.normal"),
            _ => key,
        };
        SceneError::value(key, None, e.to_string())
    }
}

fn wall(
    k: usize,
    w: &WallSpec,
    count: usize,
    thickness: f64,
) -> Result<(Wall, WallMotion), SceneError> {
    let key = format!("walls[{k}]");
    let shape = match (&w.half_plane, &w.segment) {
        (Some(h), None) => Wall::half_plane(vec2(h.point), vec2(h.normal))
            .map_err(wall_error(format!("{key}.half_plane")))?,
        (None, Some(s)) => Wall::segment(vec2(s.start), vec2(s.end))
            .map_err(wall_error(format!("{key}.segment")))?,
        _ => {
            return Err(SceneError::value(
                key,
                None,
                "give exactly one of `half_plane` and `segment`",
            ));
        }
    };
    let motion = match &w.motion {
        WallMotionSpec::Fixed => WallMotion::Fixed,
        WallMotionSpec::Velocity(v) => WallMotion::Velocity(
            InvalidValue::finite_vector("WallMotion", "velocity", vec2(*v))
                .map_err(at(format!("{key}.motion.velocity")))?,
        ),
        WallMotionSpec::Servo(s) => {
            let t = format!("{key}.motion.servo");
            let positive = |name: &'static str, v: f64| {
                InvalidValue::positive("Servo", name, v).map_err(at(format!("{t}.{name}")))
            };
            let gain = positive("gain", s.gain)?;
            let max_speed = positive("max_speed", s.max_speed)?;
            let integral_time = match s.integral_time {
                Some(v) => positive("integral_time", v)?,
                None => f64::INFINITY,
            };
            let target = match (s.force, s.pressure, s.between) {
                (Some(f), None, None) => ServoTarget::Force(
                    InvalidValue::non_negative("Servo", "force", f)
                        .map_err(at(format!("{t}.force")))?,
                ),
                (None, Some(p), Some(between)) => {
                    let pressure = InvalidValue::non_negative("Servo", "pressure", p)
                        .map_err(at(format!("{t}.pressure")))?;
                    for b in between {
                        if b >= count || b == k {
                            return Err(SceneError::value(
                                format!("{t}.between"),
                                Some(b as f64),
                                format!("must name two other walls (0 to {})", count - 1),
                            ));
                        }
                    }
                    if between[0] == between[1] {
                        return Err(SceneError::value(
                            format!("{t}.between"),
                            Some(between[0] as f64),
                            "the two walls must differ",
                        ));
                    }
                    ServoTarget::Pressure {
                        pressure,
                        between,
                        thickness,
                    }
                }
                (None, Some(_), None) => {
                    return Err(SceneError::value(
                        format!("{t}.between"),
                        None,
                        "a pressure target needs `between`: the two walls whose distance is the loaded length",
                    ));
                }
                _ => {
                    return Err(SceneError::value(
                        t,
                        None,
                        "give `force`, or `pressure` with `between`",
                    ));
                }
            };
            WallMotion::Servo(Servo {
                target,
                gain,
                max_speed,
                integral_time,
            })
        }
    };
    Ok((shape, motion))
}

fn plate(p: &PlateSpec) -> Result<BackgroundPlate, SceneError> {
    let friction = PlateFriction::new(p.stiffness, p.friction).map_err(named("plate"))?;
    let pressure = match p.pressure {
        PlatePressureSpec::Weight(g) => PlatePressure::Weight {
            gravity: InvalidValue::non_negative("BackgroundPlate", "weight", g)
                .map_err(at("plate.pressure.weight"))?,
        },
        PlatePressureSpec::Uniform(u) => PlatePressure::Uniform(
            InvalidValue::non_negative("BackgroundPlate", "uniform", u)
                .map_err(at("plate.pressure.uniform"))?,
        ),
    };
    Ok(BackgroundPlate { friction, pressure })
}

fn run(r: &RunSpec) -> Result<(Option<f64>, f64, Length), SceneError> {
    let (dt, fraction) = match (r.dt, r.fraction) {
        (DtSpec::Seconds(dt), None) => (
            Some(InvalidValue::positive("run", "dt", dt).map_err(at("run.dt"))?),
            1.0,
        ),
        (DtSpec::Seconds(_), Some(f)) => {
            return Err(SceneError::value(
                "run.fraction",
                Some(f),
                "is only read with `dt = \"estimate\"`",
            ));
        }
        (DtSpec::Estimate, f) => {
            let f = f.unwrap_or(0.5);
            let f = InvalidValue::require(
                "run",
                "fraction",
                f,
                f > 0.0 && f <= 1.0,
                "must lie in (0, 1]",
            )
            .map_err(at("run.fraction"))?;
            (None, f)
        }
    };
    let length = match (r.steps, r.time) {
        (Some(n), None) => Length::Steps(n),
        (None, Some(t)) => {
            Length::Time(InvalidValue::positive("run", "time", t).map_err(at("run.time"))?)
        }
        _ => {
            return Err(SceneError::value(
                "run.steps",
                None,
                "give the run length as `steps` or `time`, one of them",
            ));
        }
    };
    Ok((dt, fraction, length))
}

type Made = (Vec<Particle>, Option<Specimen>, &'static str);

/// The most particles a scene file's specimen may ask for ([`crate::MAX_PARTICLES`]): 10⁷, about 20 GB at the
/// runner's 2 kB per particle (`docs/performance.md`). The count is estimated from the
/// generator's parameters before anything is built, so that a typo (a spacing of 1e-6
/// for 1e-2, a count with three zeros too many) is an error naming the key, not a run
/// that asks for memory until the machine runs out. Larger specimens are built from Rust.
pub const MAX_PARTICLES: f64 = 1e7;

/// Refuses a specimen of about `particles` particles beyond [`MAX_PARTICLES`], under `key`.
fn within_limit(key: String, value: f64, particles: f64) -> Result<(), SceneError> {
    if particles.is_nan() || particles > MAX_PARTICLES {
        return Err(SceneError::value(
            key,
            Some(value),
            format!(
                "the specimen would hold about {particles:.3e} particles; a scene file may \
                 ask for at most {MAX_PARTICLES:e} (build larger ones from Rust)"
            ),
        ));
    }
    Ok(())
}

fn specimen(s: &SpecimenSpec, density: f64, thickness: f64) -> Result<Made, SceneError> {
    let from_cells = |specimen: Specimen, key| {
        let particles = specimen
            .cells()
            .iter()
            .map(|c| Particle::new(c.polygon.clone(), c.pose(), density).with_thickness(thickness))
            .collect();
        (particles, Some(specimen), key)
    };
    match s {
        SpecimenSpec::RandomLattice(l) => {
            const T: &str = "specimen.random_lattice";
            let mut lattice =
                RandomLattice::new(l.spacing, l.jitter, l.seed).map_err(mesh_error(T))?;
            if let Some(f) = l.sliver_fraction {
                lattice = lattice.with_sliver_fraction(f).map_err(mesh_error(T))?;
            }
            let w = InvalidValue::positive("specimen", "width", l.width)
                .map_err(at(format!("{T}.width")))?;
            let h = InvalidValue::positive("specimen", "height", l.height)
                .map_err(at(format!("{T}.height")))?;
            let outline =
                Outline::rectangle(DVec2::ZERO, DVec2::new(w, h)).map_err(mesh_error(T))?;
            // One cell per spacing² of the outline.
            within_limit(
                format!("{T}.spacing"),
                l.spacing,
                (w / l.spacing) * (h / l.spacing),
            )?;
            Ok(from_cells(
                lattice.build(&outline).map_err(mesh_error(T))?,
                T,
            ))
        }
        SpecimenSpec::Hexagons(h) => {
            const T: &str = "specimen.hexagons";
            within_limit(
                format!("{T}.lines"),
                h.lines as f64,
                h.lines as f64 * h.per_line as f64,
            )?;
            let packing = HexagonPacking {
                layout: match h.layout {
                    LayoutSpec::Rows => HexagonLayout::Rows,
                    LayoutSpec::Columns => HexagonLayout::Columns,
                },
                short_even_lines: h.short_even_lines,
                ..HexagonPacking::new(h.lines, h.per_line, h.across_flats, h.gap)
            };
            Ok(from_cells(packing.build().map_err(mesh_error(T))?, T))
        }
        SpecimenSpec::RandomPolygons(r) => Ok((
            random_polygons(r, density, thickness)?,
            None,
            "specimen.random_polygons",
        )),
    }
}

/// The random polygons of `examples/settle.rs`: `min..=max` vertices at sorted random
/// angles on an ellipse of mean radius `radius`, slivers (less than half the circle's
/// area) drawn again.
fn random_polygons(
    r: &RandomPolygonsSpec,
    density: f64,
    thickness: f64,
) -> Result<Vec<Particle>, SceneError> {
    const T: &str = "specimen.random_polygons";
    let count_at_least = |name: &str, v: usize, min: usize| {
        if v < min {
            Err(SceneError::value(
                format!("{T}.{name}"),
                Some(v as f64),
                format!("must be at least {min}"),
            ))
        } else {
            Ok(v)
        }
    };
    count_at_least("count", r.count, 1)?;
    within_limit(format!("{T}.count"), r.count as f64, r.count as f64)?;
    count_at_least("columns", r.columns, 1)?;
    count_at_least("min_vertices", r.min_vertices, 3)?;
    count_at_least("max_vertices", r.max_vertices, r.min_vertices)?;
    if r.max_vertices > MAX_VERTICES {
        return Err(SceneError::value(
            format!("{T}.max_vertices"),
            Some(r.max_vertices as f64),
            format!("must be at most {MAX_VERTICES}"),
        ));
    }
    let radius = InvalidValue::positive("specimen", "radius", r.radius)
        .map_err(at(format!("{T}.radius")))?;
    let pitch = r.pitch.unwrap_or(2.8 * radius);
    let pitch = InvalidValue::require(
        "specimen",
        "pitch",
        pitch,
        pitch > 2.5 * radius,
        "must exceed 2.5 × radius (the largest polygon's diameter)",
    )
    .map_err(at(format!("{T}.pitch")))?;
    let origin = InvalidValue::finite_vector("specimen", "origin", vec2(r.origin))
        .map_err(at(format!("{T}.origin")))?;
    let speed = InvalidValue::non_negative("specimen", "speed", r.speed)
        .map_err(at(format!("{T}.speed")))?;
    let spin =
        InvalidValue::non_negative("specimen", "spin", r.spin).map_err(at(format!("{T}.spin")))?;
    let mut rng = ChaCha8Rng::seed_from_u64(r.seed);
    let symmetric = |rng: &mut ChaCha8Rng, half: f64| {
        if half > 0.0 {
            rng.random_range(-half..half)
        } else {
            0.0
        }
    };
    (0..r.count)
        .map(|k| {
            let (row, col) = (k / r.columns, k % r.columns);
            let centre = origin + pitch * DVec2::new(col as f64 + 0.5, row as f64 + 0.5);
            // Drawn in the order of `examples/settle.rs`, so that the same seed gives its
            // particles.
            let v = DVec2::new(symmetric(&mut rng, speed), symmetric(&mut rng, speed));
            let shape = random_polygon(&mut rng, radius, r.min_vertices, r.max_vertices)
                .ok_or_else(|| {
                    SceneError::value(
                        format!("{T}.radius"),
                        Some(radius),
                        "no convex polygon could be drawn",
                    )
                })?;
            let angle = rng.random_range(0.0..std::f64::consts::TAU);
            let omega = symmetric(&mut rng, spin);
            Ok(Particle::new(shape, Pose::new(centre, angle), density)
                .with_thickness(thickness)
                .with_velocity(v, omega))
        })
        .collect()
}

fn random_polygon(
    rng: &mut ChaCha8Rng,
    radius: f64,
    min: usize,
    max: usize,
) -> Option<ConvexPolygon> {
    for _ in 0..10_000 {
        let n = rng.random_range(min..=max);
        let mut angles: Vec<f64> = (0..n)
            .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
            .collect();
        angles.sort_by(f64::total_cmp);
        let stretch = rng.random_range(0.75..1.25);
        let vertices: Vec<DVec2> = angles
            .iter()
            .map(|a| DVec2::new(stretch * a.cos(), a.sin() / stretch) * radius)
            .collect();
        if let Ok(p) = ConvexPolygon::new(&vertices)
            && p.area() > 0.5 * std::f64::consts::PI * radius * radius
        {
            return Some(p);
        }
    }
    None
}

fn group_motion(
    k: usize,
    g: &GroupMotionSpec,
    specimen: Option<&Specimen>,
    specimen_key: &str,
) -> Result<(Vec<u32>, Motion), SceneError> {
    let key = format!("motion[{k}]");
    let Some(specimen) = specimen else {
        return Err(SceneError::value(
            format!("{key}.group"),
            None,
            format!("`{specimen_key}` has no groups"),
        ));
    };
    let members = specimen
        .require_group(&g.group)
        .map_err(|e| SceneError::value(format!("{key}.group"), None, e.to_string()))?;
    for (name, v) in [("x", g.x), ("y", g.y), ("rotation", g.rotation)] {
        if let Some(v) = v {
            InvalidValue::finite("motion", "velocity", v).map_err(at(format!("{key}.{name}")))?;
        }
    }
    if g.x.is_none() && g.y.is_none() && g.rotation.is_none() {
        return Err(SceneError::value(
            key,
            None,
            "prescribe at least one of `x`, `y`, `rotation`",
        ));
    }
    Ok((
        members.to_vec(),
        Motion::Partial {
            x: g.x,
            y: g.y,
            rotation: g.rotation,
        },
    ))
}
