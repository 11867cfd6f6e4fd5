//! An observer that records chosen quantities every n steps and writes them as a chart.

use std::path::{Path, PathBuf};

use dem_core::{DemError, EnergyLedger, Flow, Observer, SimulationView};

use crate::chart::{LineChart, Series, write_line_chart};
use crate::error::PlotError;

/// A quantity read from the simulation.
type Quantity<S> = Box<dyn Fn(&S) -> f64>;

/// An [`Observer`] that records chosen quantities against one abscissa every n steps
/// (the steps that are multiples of n, counted from the start of the run) and writes
/// them as a [`LineChart`] to an SVG file: on request ([`write`](Self::write)), or at
/// the end ([`finish`](Self::finish)).
///
/// A sample whose value is not finite is kept and left out of the drawing (the line is
/// broken there); writing before any sample is refused with [`PlotError::NoData`].
///
/// ```
/// use dem_core::prelude::*;
/// use dem_plot::ChartRecorder;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::from_position(DVec2::new(0.0, 0.02)), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p)
///     .gravity(DVec2::new(0.0, -9.81)).dt(1e-4).build().unwrap();
/// let path = std::env::temp_dir().join(format!("dem-plot-recorder-doc-{}.svg", std::process::id()));
/// let mut fall = ChartRecorder::new(&path, 10, "a falling pentagon", "time (s)", "height (m)",
///         |s: &Simulation<_, _, _>| s.time())
///     .quantity("centroid", |s: &Simulation<_, _, _>| s.position(0).y);
/// sim.run(100, &mut fall).unwrap();
/// assert_eq!(fall.samples(), 10);
/// let written = fall.finish().unwrap();
/// assert!(std::fs::read_to_string(&written).unwrap().contains("centroid"));
/// # std::fs::remove_file(&written).unwrap();
/// ```
pub struct ChartRecorder<S: ?Sized> {
    path: PathBuf,
    every: u64,
    template: LineChart,
    x: Quantity<S>,
    quantities: Vec<(String, Quantity<S>)>,
    samples: Vec<(f64, Vec<f64>)>,
}

impl<S: ?Sized> std::fmt::Debug for ChartRecorder<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChartRecorder")
            .field("path", &self.path)
            .field("every", &self.every)
            .field("title", &self.template.title)
            .field(
                "quantities",
                &self.quantities.iter().map(|q| &q.0).collect::<Vec<_>>(),
            )
            .field("samples", &self.samples.len())
            .finish()
    }
}

impl<S: ?Sized> ChartRecorder<S> {
    /// A recorder writing to `path` every `every` steps (at least 1), its chart titled
    /// `title` with the axes' labels (with units), `x` the abscissa of each sample (the
    /// time, a wall's displacement). No quantity yet: add them with
    /// [`quantity`](Self::quantity).
    pub fn new(
        path: impl AsRef<Path>,
        every: u64,
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: impl Fn(&S) -> f64 + 'static,
    ) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            every: every.max(1),
            template: LineChart::new(title, x_label, y_label),
            x: Box::new(x),
            quantities: Vec::new(),
            samples: Vec::new(),
        }
    }

    /// The same recorder with the quantity `name` (its series in the chart) added.
    /// Quantities added after the first sample get NaN for the samples before.
    pub fn quantity(
        mut self,
        name: impl Into<String>,
        value: impl Fn(&S) -> f64 + 'static,
    ) -> Self {
        self.quantities.push((name.into(), Box::new(value)));
        self
    }

    /// The same recorder drawing into `chart` (its title, labels, scales, legend, notes
    /// and size; its series are replaced by the recorded ones).
    pub fn chart_style(mut self, chart: LineChart) -> Self {
        self.template = chart;
        self
    }

    /// Records a sample of `sim` now (the observer does this every n steps).
    pub fn record(&mut self, sim: &S) {
        let x = (self.x)(sim);
        let values = self.quantities.iter().map(|(_, q)| q(sim)).collect();
        self.samples.push((x, values));
    }

    /// The samples recorded.
    pub fn samples(&self) -> usize {
        self.samples.len()
    }

    /// The file the chart goes to.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The chart of the samples so far: one series per quantity.
    pub fn chart(&self) -> LineChart {
        let mut chart = self.template.clone();
        chart.series = self
            .quantities
            .iter()
            .enumerate()
            .map(|(k, (name, _))| {
                let points = self
                    .samples
                    .iter()
                    .map(|(x, v)| (*x, v.get(k).copied().unwrap_or(f64::NAN)))
                    .collect();
                Series::new(name.clone(), points)
            })
            .collect();
        chart
    }

    /// Writes the chart of the samples so far to the file (replacing it). Fails with
    /// [`PlotError::NoData`] before the first sample or without quantities.
    pub fn write(&self) -> Result<(), PlotError> {
        if self.samples.is_empty() {
            return Err(PlotError::no_data(
                &self.template.title,
                "no sample recorded yet",
            ));
        }
        write_line_chart(&self.path, &self.chart())
    }

    /// Writes the chart ([`write`](Self::write)) and returns its file.
    pub fn finish(self) -> Result<PathBuf, PlotError> {
        self.write()?;
        Ok(self.path)
    }
}

impl<S: SimulationView + ?Sized + 'static> ChartRecorder<S> {
    /// The energy chart of a run against time: the kinetic and elastic energy, the
    /// energy dissipated, the work done from outside (gravity and drivers) and the
    /// ledger's balance (see [`energy_series`]).
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::from_position(DVec2::new(0.0, 0.02)), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .gravity(DVec2::new(0.0, -9.81)).dt(1e-4).build().unwrap();
    /// let path = std::env::temp_dir().join(format!("dem-plot-energy-doc-{}.svg", std::process::id()));
    /// let mut energy = dem_plot::ChartRecorder::<Simulation<_, _, _>>::energy(&path, 5, "falling");
    /// sim.run(50, &mut energy).unwrap();
    /// assert_eq!(energy.chart().series.len(), 5);
    /// energy.write().unwrap();
    /// # std::fs::remove_file(&path).unwrap();
    /// ```
    pub fn energy(path: impl AsRef<Path>, every: u64, title: impl Into<String>) -> Self {
        let mut recorder = Self::new(path, every, title, "time (s)", "energy (J)", |s: &S| {
            s.time()
        });
        for (name, term) in ENERGY_TERMS {
            recorder = recorder.quantity(name, move |s: &S| term(s.energy()));
        }
        recorder
    }
}

/// A term of the energy chart: its name and how it is read from the ledger.
type Term = (&'static str, fn(&EnergyLedger) -> f64);

/// The terms of the energy chart.
const ENERGY_TERMS: [Term; 5] = [
    ("kinetic", |e| e.kinetic),
    ("elastic", |e| e.elastic),
    ("dissipated", |e| e.dissipated()),
    ("external work", |e| e.external_work()),
    ("balance", |e| e.balance()),
];

/// The series of an energy chart of `samples` (time in s, the ledger then): the kinetic
/// and elastic energy, the energy dissipated (damping, friction, bonds), the work done
/// from outside (gravity, drivers) and the balance, in J.
///
/// ```
/// use dem_core::EnergyLedger;
/// let e = EnergyLedger { kinetic: 2.0, gravity_work: 2.0, ..Default::default() };
/// let series = dem_plot::energy_series(&[(0.0, EnergyLedger::default()), (1.0, e)]);
/// assert_eq!(series[0].name, "kinetic");
/// assert_eq!(series[0].points, [(0.0, 0.0), (1.0, 2.0)]);
/// assert_eq!(series[4].points[1], (1.0, 0.0)); // the balance
/// ```
pub fn energy_series(samples: &[(f64, EnergyLedger)]) -> Vec<Series> {
    ENERGY_TERMS
        .iter()
        .map(|(name, term)| {
            Series::new(*name, samples.iter().map(|(t, e)| (*t, term(e))).collect())
        })
        .collect()
}

impl<S: SimulationView + ?Sized> Observer<S> for ChartRecorder<S> {
    fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
        self.record(sim);
        Ok(Flow::Continue)
    }

    fn interval(&self) -> u64 {
        self.every
    }
}
