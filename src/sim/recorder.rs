//! The one run loop and what a run keeps of itself, whichever stepper moves it:
//! the time grid, the progress reports, the streamed chunks, the trace, the metrics
//! accumulator, and the rules by which a stopped run's trace ends.

use super::metrics::{Accumulator, Metrics};
use super::{Sample, Stats, Status, Trace, Watch};
use crate::scenario::Scenario;

/// How many times a run reports its progress.
const PROGRESS_REPORTS: u64 = 100;

/// The run's time grid t_n = n t_f / N, n = 0..=N, with the output grid on every
/// `every`-th point and the last.
#[derive(Clone, Copy, Debug)]
pub(super) struct Grid {
    steps: u64,
    every: u64,
    t_f: f64,
    /// Whether the last point is t_f itself rather than N t_f / N, which rounds
    /// away from t_f for some N and t_f. The sampled-data loop pins it; the
    /// continuous loop's results were fixed with the quotient.
    ends_on_t_f: bool,
}

impl Grid {
    /// `steps` segments over [0, t_f], output on every `every`-th point.
    pub(super) fn new(steps: u64, every: u64, t_f: f64, ends_on_t_f: bool) -> Self {
        Self {
            steps,
            every,
            t_f,
            ends_on_t_f,
        }
    }

    /// t_n. n t_f / N rather than n dt: the grid times are then the correctly
    /// rounded decimals (144.98, not 144.98000000000002).
    fn time(&self, n: u64) -> f64 {
        if n == self.steps && self.ends_on_t_f {
            self.t_f
        } else {
            n as f64 * self.t_f / self.steps as f64
        }
    }

    /// Whether point `n` is on the output grid.
    fn is_output(&self, n: u64) -> bool {
        n % self.every == 0 || n == self.steps
    }
}

/// What moves a run from one grid point to the next, telling a [`Recorder`] the
/// step points it reaches: the continuous closed loop under an integrator, or a
/// sampled-data controller with the plant between its samples.
pub(super) trait GridStepper<const N: usize> {
    /// Takes the state to grid point `n` at time `t` into the record, or says how
    /// the run stopped there.
    fn arrive(&mut self, n: u64, t: f64, record: &mut Recorder<'_, N>) -> Result<(), Status>;
    /// Moves the state from grid time `t` to `t_next`, recording the step points
    /// in between, or says how the run stopped on the way.
    fn advance(&mut self, t: f64, t_next: f64, record: &mut Recorder<'_, N>) -> Result<(), Status>;
    /// The sample at the state the run stopped on at `t_stop`, when the stop came
    /// before that state was recorded and the state can still be evaluated.
    fn observe_stop(&mut self, t_stop: f64) -> Option<Sample<N>>;
    /// The work the run did.
    fn stats(&self) -> Stats;
}

/// The trace, the metrics and the watch of one run.
pub(super) struct Recorder<'w, const N: usize> {
    grid: Grid,
    report_every: u64,
    watch: &'w mut dyn Watch,
    chunk_points: usize,
    /// Trace rows already sent as chunks.
    chunked: usize,
    trace: Trace,
    metrics: Accumulator<N>,
    /// The last step point reached, while it is not in the trace.
    pending: Option<Sample<N>>,
}

impl<'w, const N: usize> Recorder<'w, N> {
    /// An empty record of a run of `scenario` on `grid`, told to `watch`.
    pub(super) fn new(scenario: &Scenario, grid: Grid, watch: &'w mut dyn Watch) -> Self {
        Self {
            grid,
            report_every: (grid.steps / PROGRESS_REPORTS).max(1),
            chunk_points: watch.chunk_points(),
            watch,
            chunked: 0,
            trace: Trace::with_capacity((grid.steps / grid.every + 2) as usize, N),
            metrics: Accumulator::new(&scenario.task.kappa_c, &scenario.actuator.tau_m),
            pending: None,
        }
    }

    /// Whether grid point `n` is on the output grid.
    pub(super) fn is_output(&self, n: u64) -> bool {
        self.grid.is_output(n)
    }

    /// Takes `sample` into the metrics.
    pub(super) fn measure(&mut self, sample: &Sample<N>) {
        self.metrics.add(sample);
    }

    /// The run has reached `sample`: it enters the trace when `keep` (and the watch
    /// gets a chunk when enough rows are new); otherwise it waits as the last point
    /// not in the trace, which the trace ends on if the run ends there.
    pub(super) fn reach(&mut self, sample: &Sample<N>, keep: bool) {
        if !keep {
            self.pending = Some(*sample);
            return;
        }
        self.keep(sample);
        if self.chunk_points > 0 && self.trace.len() - self.chunked >= self.chunk_points {
            self.watch.chunk(&self.trace, self.chunked);
            self.chunked = self.trace.len();
        }
    }

    /// `sample` enters the trace.
    fn keep(&mut self, sample: &Sample<N>) {
        self.trace.push(sample);
        self.pending = None;
    }

    /// The time of grid point `n`, telling the watch the run's progress about
    /// every hundredth of the grid.
    fn time(&mut self, n: u64) -> f64 {
        if n % self.report_every == 0 {
            self.watch.progress(n as f64 / self.grid.steps as f64);
        }
        self.grid.time(n)
    }

    /// The trace's last rows for a run that ended with `status`, then the final
    /// chunk. A stop in the first stage of a step leaves the state it started from
    /// unrecorded: the trace still ends on it, with the values that stopped the run,
    /// after the last step point before it. Otherwise the trace ends on the last
    /// step point reached.
    fn end(&mut self, status: &Status, stepper: &mut impl GridStepper<N>) {
        if let Some(t_stop) = status.stop_time() {
            if self.metrics.last().is_none_or(|s| s.t < t_stop) {
                if let Some(sample) = stepper.observe_stop(t_stop) {
                    if let Some(previous) = self.pending.take() {
                        self.keep(&previous);
                    }
                    if sample.is_finite() {
                        self.measure(&sample);
                    }
                    self.keep(&sample);
                }
            }
        }
        if let Some(last) = self.pending.take() {
            self.keep(&last);
        }
        self.watch.chunk(&self.trace, self.chunked);
    }
}

/// The run loop: `stepper` arrives at each grid point in turn and advances to the
/// next, until the last point or a stop. Returns how the run ended, its trace, its
/// metrics and its work.
pub(super) fn run_on_grid<const N: usize>(
    mut stepper: impl GridStepper<N>,
    mut record: Recorder<'_, N>,
) -> (Status, Trace, Metrics, Stats) {
    let steps = record.grid.steps;
    let mut status = Status::Ok;
    for n in 0..=steps {
        let t = record.time(n);
        if let Err(stop) = stepper.arrive(n, t, &mut record) {
            status = stop;
            break;
        }
        if n == steps {
            break;
        }
        let t_next = record.grid.time(n + 1);
        if let Err(stop) = stepper.advance(t, t_next, &mut record) {
            status = stop;
            break;
        }
    }
    record.end(&status, &mut stepper);
    let metrics = record.metrics.finish();
    (status, record.trace, metrics, stepper.stats())
}
