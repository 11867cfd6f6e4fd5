//! The simulated time.

/// The time step Δt, the simulated time and the steps taken.
///
/// The time is advanced by adding Δt once per step (not as `steps · Δt`), so that Δt may
/// change during a run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Clock {
    /// The time step Δt (s in SI).
    pub dt: f64,
    /// The simulated time (s in SI).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
}

impl Clock {
    /// A clock at t = 0 with step `dt`.
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            time: 0.0,
            steps: 0,
        }
    }

    /// One step done.
    pub fn tick(&mut self) {
        self.time += self.dt;
        self.steps += 1;
    }
}
