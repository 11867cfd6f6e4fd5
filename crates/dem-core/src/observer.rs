//! Observers: code called between steps of [`Simulation::run`](crate::Simulation::run),
//! that may record, stop the run, or fail it.

use crate::{DemError, SimulationView};

/// What an observer tells the run after looking at a step.
///
/// ```
/// use dem_core::Flow;
/// assert_eq!(Flow::default(), Flow::Continue);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Flow {
    /// Go on.
    #[default]
    Continue,
    /// Stop the run after this step (the step is kept: the state is the one observed).
    Stop,
}

/// Called by [`Simulation::run`](crate::Simulation::run) after every
/// [`interval`](Self::interval)-th step, with read-only access to the simulation. It may
/// stop the run ([`Flow::Stop`]) or fail it (an `Err`, which `run` returns).
///
/// * `()` is the no-op observer.
/// * A closure `FnMut(&S)` is an observer called every step; it may return nothing, a
///   [`Flow`], or a `Result` of either whose error converts into [`DemError`] (an
///   `std::io::Error` of a file it writes, say).
/// * [`Every`] calls an observer every n steps.
/// * A tuple of observers is an observer: each member is called at its own interval, and
///   the run stops when any member says so.
///
/// A closure names the type it observes: `|s: &Simulation<_, _, _>|` (laws, cohesion and
/// integrator left to inference) works whatever the scene's types.
///
/// ```
/// use dem_core::prelude::*;
/// /// Stops the run once a particle is faster than `limit`.
/// struct SpeedLimit { limit: f64, seen: f64 }
/// impl<S: SimulationView> Observer<S> for SpeedLimit {
///     fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
///         for i in 0..sim.particle_count() {
///             self.seen = self.seen.max(sim.velocity(i).length());
///         }
///         Ok(if self.seen > self.limit { Flow::Stop } else { Flow::Continue })
///     }
/// }
///
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -10.0))
///     .integrator(VelocityVerlet).dt(1e-3).build().unwrap();
/// let mut times = Vec::new();
/// // A tuple: the speed limit every step, a record every 2 steps.
/// let mut both = (
///     SpeedLimit { limit: 0.05, seen: 0.0 },
///     Every::new(2, |s: &Simulation<_, _, _>| times.push(s.step_count())),
/// );
/// let taken = sim.run(100, &mut both).unwrap();
/// assert_eq!(taken, 6); // v = 10 m/s² · 6 ms > 0.05 m/s
/// assert!(both.0.seen > 0.05);
/// drop(both);
/// assert_eq!(times, [2, 4, 6]);
/// ```
pub trait Observer<S: ?Sized> {
    /// Looks at the simulation after a step.
    fn observe(&mut self, sim: &S) -> Result<Flow, DemError>;
    /// Steps between calls (1: every step; `u64::MAX`: never).
    fn interval(&self) -> u64 {
        1
    }
}

/// Whether an observer with `interval` is due after step `step`.
#[inline]
pub(crate) fn due(step: u64, interval: u64) -> bool {
    interval != u64::MAX && step.is_multiple_of(interval)
}

impl<S: ?Sized> Observer<S> for () {
    fn observe(&mut self, _: &S) -> Result<Flow, DemError> {
        Ok(Flow::Continue)
    }
    fn interval(&self) -> u64 {
        u64::MAX
    }
}

/// What a closure observer may return: nothing, a [`Flow`], or a `Result` of either whose
/// error converts into [`DemError`].
///
/// ```
/// use dem_core::{Flow, Outcome};
/// assert_eq!(().into_flow().unwrap(), Flow::Continue);
/// let failed: Result<(), std::io::Error> = Err(std::io::Error::other("disk full"));
/// assert!(failed.into_flow().is_err());
/// ```
pub trait Outcome {
    /// The flow, or the error.
    fn into_flow(self) -> Result<Flow, DemError>;
}

impl Outcome for () {
    fn into_flow(self) -> Result<Flow, DemError> {
        Ok(Flow::Continue)
    }
}

impl Outcome for Flow {
    fn into_flow(self) -> Result<Flow, DemError> {
        Ok(self)
    }
}

impl<E: Into<DemError>> Outcome for Result<(), E> {
    fn into_flow(self) -> Result<Flow, DemError> {
        self.map(|()| Flow::Continue).map_err(Into::into)
    }
}

impl<E: Into<DemError>> Outcome for Result<Flow, E> {
    fn into_flow(self) -> Result<Flow, DemError> {
        self.map_err(Into::into)
    }
}

impl<S: ?Sized, R: Outcome, F: FnMut(&S) -> R> Observer<S> for F {
    fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
        self(sim).into_flow()
    }
}

/// Calls `observer` every `interval` steps.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
/// let mut seen = Vec::new();
/// sim.run(30, &mut Every::new(10, |s: &Simulation<_, _, _>| seen.push(s.step_count()))).unwrap();
/// assert_eq!(seen, [10, 20, 30]);
/// ```
#[derive(Clone, Debug)]
pub struct Every<O> {
    interval: u64,
    observer: O,
}

impl<O> Every<O> {
    /// Wraps `observer` to be called every `interval` steps (at least 1).
    ///
    /// ```
    /// # use dem_core::{Every, Observer};
    /// let e = Every::new(0, ());
    /// assert_eq!(Observer::<()>::interval(&e), 1);
    /// ```
    pub fn new(interval: u64, observer: O) -> Self {
        Self {
            interval: interval.max(1),
            observer,
        }
    }

    /// The wrapped observer.
    ///
    /// ```
    /// # use dem_core::Every;
    /// assert_eq!(Every::new(5, 7).into_inner(), 7);
    /// ```
    pub fn into_inner(self) -> O {
        self.observer
    }
}

impl<S: ?Sized, O: Observer<S>> Observer<S> for Every<O> {
    fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
        self.observer.observe(sim)
    }
    fn interval(&self) -> u64 {
        self.interval
    }
}

/// Observers combined in a tuple: called every step, each member at its own interval,
/// in order; the run stops after a step at which any member said [`Flow::Stop`], and fails
/// at the first member that fails.
macro_rules! tuple_observer {
    ($($name:ident)+) => {
        impl<S: SimulationView + ?Sized, $($name: Observer<S>),+> Observer<S> for ($($name,)+) {
            #[allow(non_snake_case)]
            fn observe(&mut self, sim: &S) -> Result<Flow, DemError> {
                let step = sim.step_count();
                let ($($name,)+) = self;
                let mut flow = Flow::Continue;
                $(
                    if due(step, $name.interval()) && $name.observe(sim)? == Flow::Stop {
                        flow = Flow::Stop;
                    }
                )+
                Ok(flow)
            }
        }
    };
}

tuple_observer!(A B);
tuple_observer!(A B C);
tuple_observer!(A B C D);
tuple_observer!(A B C D E);
