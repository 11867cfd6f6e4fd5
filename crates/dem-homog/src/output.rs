//! Field output per base particle: CSV and legacy VTK, for colour maps (Figs. 17 and 21).

use std::fmt;
use std::io::{self, Write};

use glam::{DMat2, DVec2};

use crate::{Averages, Field, GradientFit, RveRecord};

/// The CSV columns, in order (see [`Field::write_csv`]).
pub const CSV_COLUMNS: &[&str] = &[
    "base",
    "x",
    "y",
    "x_ref",
    "y_ref",
    "members",
    "boundary",
    "averages_status",
    "volume",
    "reference_volume",
    "T_xx",
    "T_xy",
    "T_yx",
    "T_yy",
    "T_skew",
    "member_area",
    "Tc_xx",
    "Tc_xy",
    "Tc_yx",
    "Tc_yy",
    "Mbar_x",
    "Mbar_y",
    "MM_x",
    "MM_y",
    "net_fx",
    "net_fy",
    "boundary_moment",
    "net_moment",
    "eps_xx",
    "eps_xy",
    "eps_yy",
    "H_xx",
    "H_xy",
    "H_yx",
    "H_yy",
    "L_xx",
    "L_xy",
    "L_yx",
    "L_yy",
    "kappa_x",
    "kappa_y",
    "mean_rotation",
    "fit_status",
    "F_xx",
    "F_xy",
    "F_yx",
    "F_yy",
    "G_xxx",
    "G_xxy",
    "G_xyy",
    "G_yxx",
    "G_yxy",
    "G_yyy",
    "K_xxxx",
    "K_xxxy",
    "K_xxyy",
    "K_xyyy",
    "K_yxxx",
    "K_yxxy",
    "K_yxyy",
    "K_yyyy",
    "fit_rms",
    "fit_max",
];

/// Components of a tensor in row-major order: T_xx, T_xy, T_yx, T_yy.
fn rows(m: DMat2) -> [f64; 4] {
    [m.x_axis.x, m.y_axis.x, m.x_axis.y, m.y_axis.y]
}

fn averages_values(a: &Averages) -> Vec<f64> {
    let mut v = vec![a.volume, a.reference_volume];
    v.extend(rows(a.stress));
    v.push(a.stress_skew());
    v.push(a.member_area);
    v.extend(rows(a.contact_stress));
    v.extend([a.couple_stress.x, a.couple_stress.y]);
    v.extend([a.moment_stress.x, a.moment_stress.y]);
    v.extend([
        a.net_force.x,
        a.net_force.y,
        a.boundary_moment,
        a.net_moment,
    ]);
    v.extend([a.strain.x_axis.x, a.strain.y_axis.x, a.strain.y_axis.y]);
    v.extend(rows(a.displacement_gradient));
    v.extend(rows(a.velocity_gradient));
    v.extend([a.curvature.x, a.curvature.y, a.mean_rotation]);
    v
}
const AVERAGES_COUNT: usize = 33;

fn fit_values(f: &GradientFit) -> Vec<f64> {
    let mut v = rows(f.f).to_vec();
    for g in &f.g {
        v.extend([g.x_axis.x, g.y_axis.x, g.y_axis.y]);
    }
    for k in &f.k {
        v.extend(k);
    }
    v.extend([f.residual_rms, f.residual_max]);
    v
}
const FIT_COUNT: usize = 20;

fn write_values(w: &mut impl Write, values: &[f64]) -> io::Result<()> {
    for x in values {
        write!(w, ",{x:e}")?;
    }
    Ok(())
}

impl Field {
    /// Writes one CSV row per base particle under a header of [`CSV_COLUMNS`].
    ///
    /// Numbers are written in the shortest form that reads back to the same `f64`
    /// (`{:e}`). `averages_status` and `fit_status` are `ok`, `off` (fit not requested) or
    /// the [`RveIssue::code`](crate::RveIssue::code) of the problem; the columns of a
    /// missing value hold `NaN`. Tensor columns are named component by component: `T_xy`
    /// is row x, column y; `G_abc` and `K_abcd` as in [`GradientFit`].
    ///
    /// ```
    /// use dem_homog::{Field, RveRecord, CSV_COLUMNS};
    /// let field = Field { records: vec![RveRecord::default(); 2], ..Field::default() };
    /// let mut out = Vec::new();
    /// field.write_csv(&mut out).unwrap();
    /// let text = String::from_utf8(out).unwrap();
    /// let lines: Vec<&str> = text.lines().collect();
    /// assert_eq!(lines.len(), 3);
    /// assert_eq!(lines[0].split(',').count(), CSV_COLUMNS.len());
    /// assert_eq!(lines[1].split(',').count(), CSV_COLUMNS.len());
    /// ```
    pub fn write_csv(&self, mut w: impl Write) -> io::Result<()> {
        writeln!(w, "{}", CSV_COLUMNS.join(","))?;
        for r in &self.records {
            write!(
                w,
                "{},{:e},{:e},{:e},{:e},{},{}",
                r.base,
                r.position.x,
                r.position.y,
                r.reference_position.x,
                r.reference_position.y,
                r.members,
                r.boundary_particles
            )?;
            match &r.averages {
                Ok(a) => {
                    write!(w, ",ok")?;
                    write_values(&mut w, &averages_values(a))?;
                }
                Err(issue) => {
                    write!(w, ",{}", issue.code())?;
                    write_values(&mut w, &[f64::NAN; AVERAGES_COUNT])?;
                }
            }
            match &r.gradient {
                Some(Ok(f)) => {
                    write!(w, ",ok")?;
                    write_values(&mut w, &fit_values(f))?;
                }
                Some(Err(issue)) => {
                    write!(w, ",{}", issue.code())?;
                    write_values(&mut w, &[f64::NAN; FIT_COUNT])?;
                }
                None => {
                    write!(w, ",off")?;
                    write_values(&mut w, &[f64::NAN; FIT_COUNT])?;
                }
            }
            writeln!(w)?;
        }
        Ok(())
    }

    /// Writes the field as a legacy-VTK (ASCII, `POLYDATA`) file of points, one vertex
    /// per base particle at its current centre, with point data for a colour map:
    /// scalars `base`, `members`, `boundary`, `volume`, `mean_stress`, `stress_skew`,
    /// `mean_rotation` (and `fit_rms` with a fit); vectors `displacement`,
    /// `couple_stress`, `curvature`; 3 × 3 tensors (the in-plane block, zeros out of
    /// plane) `stress`, `contact_stress`, `strain`, `displacement_gradient`, `velocity_gradient` (and `F`,
    /// with F_zz = 1, with a fit).
    ///
    /// The legacy ASCII reader of VTK does not read NaN, so only the records with every
    /// requested value (averages, and the fit when one is requested) are written; the CSV
    /// keeps the others with their issue. Returns the number of points written.
    ///
    /// ```
    /// use dem_homog::{Field, RveRecord};
    /// let field = Field { records: vec![RveRecord::default(); 3], ..Field::default() };
    /// let mut out = Vec::new();
    /// assert_eq!(field.write_vtk(&mut out).unwrap(), 3);
    /// let text = String::from_utf8(out).unwrap();
    /// assert!(text.starts_with("# vtk DataFile Version 3.0"));
    /// assert!(text.contains("POINTS 3 double"));
    /// assert!(text.contains("TENSORS stress double"));
    /// ```
    pub fn write_vtk(&self, mut w: impl Write) -> io::Result<usize> {
        let complete: Vec<VtkPoint<'_>> = self.records.iter().filter_map(VtkPoint::of).collect();
        // Either every written record has a fit or none has.
        let with_fit = complete.first().is_some_and(|c| c.fit.is_some());
        let n = complete.len();
        writeln!(w, "# vtk DataFile Version 3.0")?;
        writeln!(w, "dem-homog RVE{} field at t = {:e}", self.size, self.time)?;
        writeln!(w, "ASCII")?;
        writeln!(w, "DATASET POLYDATA")?;
        writeln!(w, "POINTS {n} double")?;
        for c in &complete {
            writeln!(w, "{:e} {:e} 0", c.record.position.x, c.record.position.y)?;
        }
        writeln!(w, "VERTICES {n} {}", 2 * n)?;
        for i in 0..n {
            writeln!(w, "1 {i}")?;
        }
        writeln!(w, "POINT_DATA {n}")?;
        write_vtk_point_data(&mut w, &complete, with_fit)?;
        Ok(n)
    }
}

/// A record the VTK file shows: its averages, and its fit if one was requested.
struct VtkPoint<'a> {
    record: &'a RveRecord,
    averages: &'a Averages,
    fit: Option<&'a GradientFit>,
}

impl<'a> VtkPoint<'a> {
    /// The point of `record`, unless a value it should have is missing.
    fn of(record: &'a RveRecord) -> Option<Self> {
        let averages = record.averages.as_ref().ok()?;
        let fit = match &record.gradient {
            None => None,
            Some(Ok(f)) => Some(f),
            Some(Err(_)) => return None,
        };
        Some(Self {
            record,
            averages,
            fit,
        })
    }
}

/// The `POINT_DATA` sections of the VTK file: scalars, vectors and tensors per point, and
/// the fit's when `with_fit`.
fn write_vtk_point_data(
    w: &mut dyn Write,
    points: &[VtkPoint<'_>],
    with_fit: bool,
) -> io::Result<()> {
    let mut s = VtkSections { w, points };
    s.int_scalar("base", |p| p.record.base)?;
    s.int_scalar("members", |p| p.record.members)?;
    s.int_scalar("boundary", |p| p.record.boundary_particles)?;
    s.scalar("volume", |p| p.averages.volume)?;
    s.scalar("mean_stress", |p| p.averages.mean_stress())?;
    s.scalar("stress_skew", |p| p.averages.stress_skew())?;
    s.scalar("mean_rotation", |p| p.averages.mean_rotation)?;
    s.vector("displacement", |p| {
        p.record.position - p.record.reference_position
    })?;
    s.vector("couple_stress", |p| p.averages.couple_stress)?;
    s.vector("curvature", |p| p.averages.curvature)?;
    s.tensor("stress", 0.0, |p| p.averages.stress)?;
    s.tensor("contact_stress", 0.0, |p| p.averages.contact_stress)?;
    s.tensor("strain", 0.0, |p| p.averages.strain)?;
    s.tensor("displacement_gradient", 0.0, |p| {
        p.averages.displacement_gradient
    })?;
    s.tensor("velocity_gradient", 0.0, |p| p.averages.velocity_gradient)?;
    if with_fit {
        s.tensor("F", 1.0, |p| p.fit.map_or(DMat2::IDENTITY, |f| f.f))?;
        s.scalar("fit_rms", |p| p.fit.map_or(0.0, |f| f.residual_rms))?;
    }
    Ok(())
}

/// Writes point-data sections of a VTK file: a header, then one value per point.
struct VtkSections<'w, 'p> {
    w: &'w mut dyn Write,
    points: &'p [VtkPoint<'p>],
}

impl VtkSections<'_, '_> {
    /// A section: its `header`, then `line` for every point.
    fn section(
        &mut self,
        header: fmt::Arguments<'_>,
        line: impl Fn(&mut dyn Write, &VtkPoint<'_>) -> io::Result<()>,
    ) -> io::Result<()> {
        writeln!(self.w, "{header}")?;
        for p in self.points {
            line(&mut *self.w, p)?;
        }
        Ok(())
    }

    /// Integer scalars `f` of the points.
    fn int_scalar(&mut self, name: &str, f: impl Fn(&VtkPoint<'_>) -> usize) -> io::Result<()> {
        self.section(
            format_args!("SCALARS {name} int 1\nLOOKUP_TABLE default"),
            |w, p| writeln!(w, "{}", f(p)),
        )
    }

    /// Scalars `f` of the points.
    fn scalar(&mut self, name: &str, f: impl Fn(&VtkPoint<'_>) -> f64) -> io::Result<()> {
        self.section(
            format_args!("SCALARS {name} double 1\nLOOKUP_TABLE default"),
            |w, p| writeln!(w, "{:e}", f(p)),
        )
    }

    /// In-plane vectors `f` of the points (z = 0).
    fn vector(&mut self, name: &str, f: impl Fn(&VtkPoint<'_>) -> DVec2) -> io::Result<()> {
        self.section(format_args!("VECTORS {name} double"), |w, p| {
            let v = f(p);
            writeln!(w, "{:e} {:e} 0", v.x, v.y)
        })
    }

    /// 3 × 3 tensors: the in-plane block `m` of the points, zeros out of plane but `zz`.
    fn tensor(
        &mut self,
        name: &str,
        zz: f64,
        m: impl Fn(&VtkPoint<'_>) -> DMat2,
    ) -> io::Result<()> {
        self.section(format_args!("TENSORS {name} double"), |w, p| {
            let [xx, xy, yx, yy] = rows(m(p));
            writeln!(w, "{xx:e} {xy:e} 0\n{yx:e} {yy:e} 0\n0 0 {zz:e}")
        })
    }
}
