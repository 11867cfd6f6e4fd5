//! Regular hexagon packings: the steel-nut specimens of Sections 6.1.2 and 6.2.2.

use dem_geom::ConvexPolygon;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::MeshError;
use crate::outline::Outline;
use crate::specimen::{Cell, Specimen};
use dem_geom::InvalidValue;

/// The owner named in this module's [`InvalidValue`]s.
const OWNER: &str = "HexagonPacking";

/// Across-flats size of an M8 hexagon nut (ISO 4032 / DIN 934): 13 mm, the nut assumed for
/// the steel-nut specimens.
///
/// ```
/// use dem_mesh::{HexagonPacking, M8_ACROSS_FLATS};
/// assert_eq!(HexagonPacking::steel_nuts().across_flats, M8_ACROSS_FLATS);
/// ```
pub const M8_ACROSS_FLATS: f64 = 0.013;

/// How the lines of a hexagon packing run.
///
/// ```
/// use dem_mesh::HexagonLayout;
/// assert_eq!(HexagonLayout::default(), HexagonLayout::Rows);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum HexagonLayout {
    /// Horizontal rows of hexagons with a vertex up ("pointy-top"): neighbours in a row
    /// share vertical faces, neighbours in adjacent rows faces at ±60°.
    #[default]
    Rows,
    /// Vertical columns of hexagons with a face up ("flat-top"): the [`Rows`](Self::Rows)
    /// packing mirrored about the diagonal; the top and bottom present flat faces.
    Columns,
}

/// A honeycomb of regular hexagons in straight lines (rows or columns), adjacent lines
/// offset by half a pitch.
///
/// The pitch (centre distance of face-sharing neighbours) is `across_flats + gap` in all
/// three face directions, so every pair of facing faces is `gap` apart; along a line the
/// pitch is `p`, across lines `p·√3/2`. With `short_even_lines` the even lines (0, 2, …)
/// hold `per_line − 1` hexagons and are the ones offset, so both ends of the packing are
/// straight; otherwise every line holds `per_line` and the odd lines are offset by `+p/2`.
/// The packing is placed with its bounding box's lower-left corner at the origin.
///
/// ```
/// use dem_mesh::HexagonPacking;
/// let nuts = HexagonPacking::steel_nuts();
/// assert_eq!(nuts.count(), 217);
/// let s = nuts.build().unwrap();
/// let e = s.outline().aabb().extent();
/// assert!((e.x - 0.1727).abs() < 1e-4 && (e.y - 0.195).abs() < 1e-12); // 17.3 cm × 19.5 cm
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HexagonPacking {
    /// The number of lines (rows for [`HexagonLayout::Rows`], columns otherwise).
    pub lines: usize,
    /// Hexagons per (long) line.
    pub per_line: usize,
    /// The hexagons' across-flats size (twice the inradius).
    pub across_flats: f64,
    /// The distance between facing faces (0: touching).
    pub gap: f64,
    /// Rows or columns.
    pub layout: HexagonLayout,
    /// Whether the even lines hold one hexagon fewer (straight ends).
    pub short_even_lines: bool,
}

impl HexagonPacking {
    /// `lines` rows of `per_line` hexagons, odd rows offset by half a pitch.
    ///
    /// ```
    /// use dem_mesh::HexagonPacking;
    /// let p = HexagonPacking::new(3, 4, 0.01, 0.0);
    /// assert_eq!(p.count(), 12);
    /// ```
    pub fn new(lines: usize, per_line: usize, across_flats: f64, gap: f64) -> Self {
        Self {
            lines,
            per_line,
            across_flats,
            gap,
            layout: HexagonLayout::Rows,
            short_even_lines: false,
        }
    }

    /// The 217 steel nuts of Section 6.1.2 ("17 cm × 19 cm").
    ///
    /// 217 = 8 × 14 + 7 × 15: fifteen vertical columns of flat-top hexagons, alternately 14
    /// and 15 nuts (the outer columns hold 14), so that the top and bottom platens meet flat
    /// faces of the seven long columns. With M8 nuts ([`M8_ACROSS_FLATS`] = 13 mm, touching)
    /// the packing is 13.28 × 13 mm = 17.3 cm wide and 15 × 13 mm = 19.5 cm high; the
    /// paper's 17 × 19 cm fits this arrangement (an across-flats size of 12.7 mm would give
    /// 16.8 × 19.0 cm), and no other row arrangement of 217 hexagons comes close to that
    /// aspect ratio.
    ///
    /// ```
    /// use dem_mesh::{HexagonLayout, HexagonPacking};
    /// let p = HexagonPacking::steel_nuts();
    /// assert_eq!((p.lines, p.per_line, p.layout), (15, 15, HexagonLayout::Columns));
    /// ```
    pub fn steel_nuts() -> Self {
        Self {
            lines: 15,
            per_line: 15,
            across_flats: M8_ACROSS_FLATS,
            gap: 0.0,
            layout: HexagonLayout::Columns,
            short_even_lines: true,
        }
    }

    /// The 22 glued nuts of Section 6.2.2 (the paper gives the count and the loading only).
    ///
    /// Assumed: the same M8 nuts, five horizontal rows of pointy-top hexagons, alternately
    /// 4, 5, 4, 5, 4 (22 = 3 × 4 + 2 × 5), touching (the glue layer's thickness is
    /// neglected). Rows fit the paper's remark that "the horizontal beams are mainly
    /// elongated whereas the diagonal ones are essentially sheared": neighbours in a row
    /// are joined horizontally, those in adjacent rows at ±60°. The specimen is
    /// 5 × 13 mm = 6.5 cm wide and (4·√3/2 + 2/√3) × 13 mm = 4.62 × 13 mm = 6.0 cm high;
    /// the upper row (4 nuts) is the loaded one. Other arrangements of 22 hexagons in rows
    /// (3 rows of 7, 8, 7; 4 rows of 6, 5, 6, 5; 9 rows of 2 and 3) are either squat,
    /// asymmetric or slender; build them with [`HexagonPacking`] if the experiment differs.
    ///
    /// ```
    /// use dem_mesh::HexagonPacking;
    /// let p = HexagonPacking::glued_nuts();
    /// assert_eq!(p.count(), 22);
    /// let s = p.build().unwrap();
    /// assert_eq!(s.group("top").len(), 4);
    /// ```
    pub fn glued_nuts() -> Self {
        Self {
            lines: 5,
            per_line: 5,
            across_flats: M8_ACROSS_FLATS,
            gap: 0.0,
            layout: HexagonLayout::Rows,
            short_even_lines: true,
        }
    }

    /// The centre distance of face-sharing neighbours, `across_flats + gap`.
    ///
    /// ```
    /// # use dem_mesh::HexagonPacking;
    /// assert_eq!(HexagonPacking::new(1, 1, 0.01, 0.002).pitch(), 0.012);
    /// ```
    pub fn pitch(&self) -> f64 {
        self.across_flats + self.gap
    }

    /// Hexagons in line `j`.
    fn line_count(&self, j: usize) -> usize {
        if self.short_even_lines && j.is_multiple_of(2) {
            self.per_line.saturating_sub(1)
        } else {
            self.per_line
        }
    }

    /// The number of hexagons.
    ///
    /// ```
    /// # use dem_mesh::HexagonPacking;
    /// assert_eq!(HexagonPacking::glued_nuts().count(), 22);
    /// ```
    pub fn count(&self) -> usize {
        (0..self.lines).map(|j| self.line_count(j)).sum()
    }

    /// Checks the parameters (also done by [`build`](Self::build)).
    ///
    /// ```
    /// use dem_mesh::HexagonPacking;
    /// assert!(HexagonPacking::new(0, 3, 0.01, 0.0).validate().is_err());
    /// assert!(HexagonPacking::new(2, 3, 0.01, -0.001).validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), MeshError> {
        InvalidValue::positive(OWNER, "across_flats", self.across_flats)?;
        InvalidValue::non_negative(OWNER, "gap", self.gap)?;
        if self.lines == 0 {
            return Err(MeshError::InvalidCount {
                name: "lines",
                value: self.lines,
                reason: "must be at least 1",
            });
        }
        let min = if self.short_even_lines { 2 } else { 1 };
        if self.per_line < min {
            return Err(MeshError::InvalidCount {
                name: "per_line",
                value: self.per_line,
                reason: "must be at least 1 (2 with short even lines)",
            });
        }
        let total = (self.lines as u64).saturating_mul(self.per_line as u64);
        if total > crate::lattice::MAX_GRID_CELLS {
            return Err(MeshError::TooManyCells {
                count: total,
                max: crate::lattice::MAX_GRID_CELLS,
            });
        }
        Ok(())
    }

    /// The hexagon index of `(line, position)` (position counted from the start of the
    /// line), if it exists.
    ///
    /// ```
    /// # use dem_mesh::HexagonPacking;
    /// let p = HexagonPacking::steel_nuts();
    /// assert_eq!(p.index(1, 0), Some(14)); // column 0 holds 14 nuts
    /// assert_eq!(p.index(0, 14), None);
    /// ```
    pub fn index(&self, line: usize, position: usize) -> Option<u32> {
        if line >= self.lines || position >= self.line_count(line) {
            return None;
        }
        let before: usize = (0..line).map(|j| self.line_count(j)).sum();
        u32::try_from(before + position).ok()
    }

    /// Builds the packing: hexagons in line order (line 0 first, each line from its start),
    /// the shared faces (facing faces within `gap`), the bounding rectangle as outline, the
    /// side groups.
    ///
    /// ```
    /// use dem_mesh::HexagonPacking;
    /// let s = HexagonPacking::new(2, 3, 0.01, 0.001).build().unwrap();
    /// // Two in-row faces per row, five faces between the rows.
    /// assert_eq!(s.adjacency().len(), 9);
    /// assert!(s.adjacency().iter().all(|e| (e.gap - 0.001).abs() < 1e-12));
    /// ```
    pub fn build(&self) -> Result<Specimen, MeshError> {
        self.validate()?;
        let s = self.across_flats;
        let p = self.pitch();
        let r = s / 3f64.sqrt(); // circumradius
        let row = p * 3f64.sqrt() * 0.5;
        // Pointy-top hexagon, counter-clockwise from 30°.
        let mut hex = vec![
            DVec2::new(0.5 * s, 0.5 * r),
            DVec2::new(0.0, r),
            DVec2::new(-0.5 * s, 0.5 * r),
            DVec2::new(-0.5 * s, -0.5 * r),
            DVec2::new(0.0, -r),
            DVec2::new(0.5 * s, -0.5 * r),
        ];
        let columns = self.layout == HexagonLayout::Columns;
        if columns {
            for v in &mut hex {
                *v = DVec2::new(v.y, v.x);
            }
            hex.reverse();
        }
        let polygon =
            ConvexPolygon::new(&hex).map_err(|source| MeshError::Polygon { index: 0, source })?;
        let mut centres = Vec::with_capacity(self.count());
        for j in 0..self.lines {
            let shifted = self.short_even_lines == j.is_multiple_of(2);
            let shift = if shifted { 0.5 * p } else { 0.0 };
            for k in 0..self.line_count(j) {
                let c = DVec2::new(shift + k as f64 * p, j as f64 * row);
                centres.push(if columns { DVec2::new(c.y, c.x) } else { c });
            }
        }
        // Lower-left corner of the bounding box at the origin.
        let lo = centres
            .iter()
            .flat_map(|c| polygon.vertices().iter().map(move |v| *c + *v))
            .fold(DVec2::splat(f64::INFINITY), DVec2::min);
        let cells: Vec<Cell> = centres
            .iter()
            .map(|c| {
                let centroid = *c - lo;
                Cell {
                    polygon: polygon.clone(),
                    centroid,
                    seed: centroid,
                    split: false,
                }
            })
            .collect();
        let polys: Vec<Vec<DVec2>> = cells.iter().map(|c| c.world_vertices().collect()).collect();
        let hi = polys
            .iter()
            .flatten()
            .fold(DVec2::splat(f64::NEG_INFINITY), |a, b| a.max(*b));
        let outline = Outline::rectangle(DVec2::ZERO, hi)?;
        Specimen::assemble(cells, &polys, outline, s, self.gap)
    }
}

/// `rows` horizontal rows of `columns` pointy-top hexagons of size `across_flats`, facing
/// faces `gap` apart, odd rows offset by half a pitch: [`HexagonPacking::new`] built.
///
/// ```
/// use dem_mesh::hexagon_packing;
/// let s = hexagon_packing(3, 4, 0.013, 0.0).unwrap();
/// assert_eq!(s.len(), 12);
/// // 3 × 3 faces within the rows, 2 × 7 between them.
/// assert_eq!(s.adjacency().len(), 9 + 14);
/// ```
pub fn hexagon_packing(
    rows: usize,
    columns: usize,
    across_flats: f64,
    gap: f64,
) -> Result<Specimen, MeshError> {
    HexagonPacking::new(rows, columns, across_flats, gap).build()
}

/// The 217-nut specimen of Section 6.1.2 ([`HexagonPacking::steel_nuts`]), with the group
/// `"softened"`: the nut whose normal contact stiffness the paper lowers by 10 % "to break
/// the symmetry". Read here as the top nut of column 8, the right-hand neighbour of the
/// centre column's top nut in the zig-zag upper row of the 15 columns.
///
/// ```
/// use dem_mesh::steel_nut_specimen;
/// let s = steel_nut_specimen().unwrap();
/// assert_eq!(s.len(), 217);
/// assert_eq!(s.group("top").len(), 7);
/// assert_eq!(s.group("softened"), &[129]);
/// ```
pub fn steel_nut_specimen() -> Result<Specimen, MeshError> {
    let p = HexagonPacking::steel_nuts();
    let mut s = p.build()?;
    let soft = p.index(8, p.line_count(8) - 1).ok_or(MeshError::NoCells)?;
    s.add_group("softened", vec![soft])?;
    Ok(s)
}

/// The 22-nut glued specimen of Section 6.2.2 ([`HexagonPacking::glued_nuts`]); the
/// `"top"` group is the loaded upper row.
///
/// ```
/// use dem_mesh::glued_nut_specimen;
/// let s = glued_nut_specimen().unwrap();
/// assert_eq!(s.len(), 22);
/// assert_eq!(s.group("bottom").len(), 4);
/// ```
pub fn glued_nut_specimen() -> Result<Specimen, MeshError> {
    HexagonPacking::glued_nuts().build()
}
