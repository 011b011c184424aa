//! What the editor derives from the active space S_n^r off the UI thread: its exact
//! dimension, and the least-change projector that a drag applies.
//!
//! The exact rank ([`SplineSpace::exact_report`]) is sparse elimination modulo primes or
//! fraction-free elimination on big integers; within the core's size limit
//! ([`blossom::triangle::dimension::MAX_EXACT_ORDINATES`], the same limit as `blossom
//! dimension`) it may still take seconds. The projector ([`SplineSpace::projector`], a
//! sparse QR factorisation) takes milliseconds on the examples and up to a fraction of a
//! second on a thousand triangles. Each (mesh, n, r) is computed once on a worker thread
//! (`std::thread` with a channel back); the results are cached by that key (the last
//! [`CACHE`] spaces), so toggling r back and forth is instant. While a space is computed the
//! panel shows "computing…" and keeps the previous result greyed.
//!
//! The browser has no threads: there each computation is a [`Job`] advanced in slices
//! between frames (the exact dimension through
//! [`blossom::triangle::dimension::AnalysisTask`], the same arithmetic as on a thread), so
//! the page keeps drawing and answering while a large space is analysed. A slice is a
//! quarter of the time between frames, from [`SLICE`] to [`MAX_SLICE`] ([`slice_budget`]):
//! at 60 frames a second that is 8 ms, and where drawing a frame takes long (software
//! WebGL: up to a second) the computation gets a fair part of it instead of finishing a
//! hundred times later, while the page still answers within [`MAX_SLICE`].

use crate::document::SceneTriangulation;
use crate::format::Num;
use blossom::triangle::dimension::{AnalysisTask, DimensionReport, Projector, SplineSpace};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Duration;

/// (exact vertex coordinates, triangles, n, r): what the exact dimension depends on.
pub(super) type ReportKey = (Vec<Vec<Num>>, Vec<[usize; 3]>, usize, usize);

/// How many spaces the cache keeps.
pub const CACHE: usize = 16;
/// How many spaces are computed at the same time at most (the others wait their turn).
const PARALLEL: usize = 2;
/// The least time a frame gives to a sliced computation (the browser).
pub const SLICE: Duration = Duration::from_millis(8);
/// The most time a frame gives to a sliced computation.
pub const MAX_SLICE: Duration = Duration::from_millis(50);

/// The time a frame gives to a sliced computation when the frames come `interval` apart
/// (`None` for the first slice): a quarter of the interval, clamped to
/// [[`SLICE`], [`MAX_SLICE`]]. The interval includes the slices themselves, so with drawing
/// time D per frame the slices settle at about D/3 within the bounds.
pub fn slice_budget(interval: Option<Duration>) -> Duration {
    interval.map_or(SLICE, |i| (i / 4).clamp(SLICE, MAX_SLICE))
}
/// The units of work (rows, column positions) between two looks at the clock.
const SLICE_UNITS: usize = 1;

/// A computation advanced in slices between frames (where there are no threads).
pub(super) trait Job<T> {
    /// Works on for about `units` steps; the result once done.
    fn advance(&mut self, units: usize) -> Option<T>;
}

/// Starts the sliced form of a computation.
type Start<T> = fn(&SceneTriangulation, usize, usize) -> Box<dyn Job<T>>;

/// A job done in one slice.
struct AtOnce<T> {
    compute: Compute<T>,
    input: Option<(SceneTriangulation, usize, usize)>,
}

impl<T> Job<T> for AtOnce<T> {
    fn advance(&mut self, _units: usize) -> Option<T> {
        let (t, n, r) = self.input.take()?;
        Some((self.compute)(&t, n, r))
    }
}

/// The exact dimension in slices: the size checks and the conditions when it starts, then
/// the elimination a few rows or columns at a time.
struct DimensionJob {
    task: Result<AnalysisTask, Option<String>>,
}

impl DimensionJob {
    fn start(t: &SceneTriangulation, n: usize, r: usize) -> Box<dyn Job<ReportEntry>> {
        let task = t
            .exact_mesh()
            .map_err(|e| e.to_string())
            .and_then(|m| SplineSpace::new(m, n, r).map_err(|e| e.to_string()))
            .and_then(|s| s.analysis_task().map_err(|e| e.to_string()));
        Box::new(DimensionJob {
            task: task.map_err(Some),
        })
    }
}

impl Job<ReportEntry> for DimensionJob {
    fn advance(&mut self, units: usize) -> Option<ReportEntry> {
        match &mut self.task {
            Err(e) => Some(ReportEntry {
                report: Err(e.take().unwrap_or_default()),
                free: None,
            }),
            Ok(task) => {
                let a = task.advance(units)?;
                let report = task.space().report_of(a);
                let free = Some(crate::picture::editor::free_flags(&report));
                Some(ReportEntry {
                    report: Ok(report),
                    free,
                })
            }
        }
    }
}

/// The exact analysis of one space.
#[derive(Debug)]
pub struct ReportEntry {
    /// The report, or the error (a too large space, an invalid mesh) as a message.
    pub report: Result<DimensionReport, String>,
    /// Per global ordinate: in the minimal determining set (drawn as free).
    pub free: Option<Vec<bool>>,
}

impl ReportEntry {
    /// The exact analysis of S_n^r on t's exact mesh.
    pub(super) fn compute(t: &SceneTriangulation, n: usize, r: usize) -> ReportEntry {
        let report = t
            .exact_mesh()
            .map_err(|e| e.to_string())
            .and_then(|m| SplineSpace::new(m, n, r).map_err(|e| e.to_string()))
            .and_then(|s| s.exact_report().map_err(|e| e.to_string()));
        let free = report.as_ref().ok().map(crate::picture::editor::free_flags);
        ReportEntry { report, free }
    }

    /// What is shown when the computation panicked.
    pub(super) fn failed() -> ReportEntry {
        ReportEntry {
            report: Err("the exact dimension could not be computed".into()),
            free: None,
        }
    }
}

/// The least-change projector onto S_n^r on t's (floating-point) mesh, or why not.
pub(super) fn build_projector(
    t: &SceneTriangulation,
    n: usize,
    r: usize,
) -> Result<Projector, String> {
    let mesh = t.mesh().map_err(|e| e.to_string())?;
    let space = SplineSpace::new(mesh, n, r).map_err(|e| e.to_string())?;
    space.projector().map_err(|e| e.to_string())
}

/// What is kept when the projector build panicked.
pub(super) fn projector_failed() -> Result<Projector, String> {
    Err("the C^r projector could not be built".into())
}

/// What the panel shows for the active space.
#[derive(Debug, Clone)]
pub struct Shown<T> {
    /// The current space's result, or (while it is computed) the last one shown, if any.
    pub entry: Option<Arc<T>>,
    /// Whether `entry` belongs to the current (mesh, n, r); false: stale, greyed.
    pub current: bool,
}

/// The exact dimension the panel shows.
pub type ReportView = Shown<ReportEntry>;

/// Computes a value of type T per space: `compute(t, n, r)`, and `failed()` when that
/// panicked.
type Compute<T> = fn(&SceneTriangulation, usize, usize) -> T;

/// Cache, running workers and the channel they answer on, for one kind of value per space.
pub(super) struct SpaceWorker<T> {
    cache: Vec<(ReportKey, Arc<T>)>,
    running: Vec<ReportKey>,
    shown: Option<Arc<T>>,
    tx: Sender<(ReportKey, T)>,
    rx: Receiver<(ReportKey, T)>,
    compute: Compute<T>,
    failed: fn() -> T,
    /// The sliced form, where there are no threads (`None`: the computation in one slice).
    start: Option<Start<T>>,
    /// Whether computations are sliced between frames instead of run on threads.
    sliced: bool,
    /// The sliced computations, oldest first (the first one advances).
    jobs: Vec<(ReportKey, Box<dyn Job<T>>)>,
    /// When the last slice started (`None` while no job runs).
    last_slice: Option<web_time::Instant>,
}

impl<T> std::fmt::Debug for SpaceWorker<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpaceWorker")
            .field("cached", &self.cache.len())
            .field("running", &self.running.len())
            .field("sliced", &self.sliced)
            .field("jobs", &self.jobs.len())
            .finish()
    }
}

/// The exact dimension of each space.
pub(super) type DimensionWorker = SpaceWorker<ReportEntry>;
/// The projector of each space.
pub(super) type ProjectorWorker = SpaceWorker<Result<Projector, String>>;

impl Default for DimensionWorker {
    fn default() -> Self {
        let mut w = SpaceWorker::new(ReportEntry::compute, ReportEntry::failed);
        w.start = Some(DimensionJob::start);
        w
    }
}

impl Default for ProjectorWorker {
    fn default() -> Self {
        SpaceWorker::new(build_projector, projector_failed)
    }
}

impl<T: Send + 'static> SpaceWorker<T> {
    fn new(compute: Compute<T>, failed: fn() -> T) -> Self {
        let (tx, rx) = channel();
        SpaceWorker {
            cache: Vec::new(),
            running: Vec::new(),
            shown: None,
            tx,
            rx,
            compute,
            failed,
            start: None,
            sliced: cfg!(target_arch = "wasm32"),
            jobs: Vec::new(),
            last_slice: None,
        }
    }

    /// Slices computations between frames even where threads exist (what the browser does;
    /// for tests).
    #[cfg(test)]
    pub fn slice_between_frames(&mut self) {
        self.sliced = true;
    }

    /// Advances the oldest sliced computation for about [`slice_budget`] of the time since
    /// the last slice.
    fn work_slice(&mut self) {
        let Some((key, job)) = self.jobs.first_mut() else {
            self.last_slice = None;
            return;
        };
        let t0 = web_time::Instant::now();
        let budget = slice_budget(self.last_slice.map(|t| t0 - t));
        self.last_slice = Some(t0);
        loop {
            let step =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job.advance(SLICE_UNITS)));
            let done = match step {
                Ok(Some(v)) => Some(v),
                Ok(None) => None,
                Err(_) => Some((self.failed)()),
            };
            if let Some(v) = done {
                let key = key.clone();
                self.jobs.remove(0);
                self.running.retain(|k| *k != key);
                self.insert(key, v);
                return;
            }
            if t0.elapsed() >= budget {
                return;
            }
        }
    }

    /// The cached value of `key`, if it has been computed (results that arrived are taken
    /// first).
    pub fn cached(&mut self, key: &ReportKey) -> Option<Arc<T>> {
        self.poll();
        self.cache
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.clone())
    }

    /// Caches a value computed elsewhere (on the UI thread, when it was needed at once).
    pub fn insert(&mut self, key: ReportKey, value: T) -> Arc<T> {
        let v = Arc::new(value);
        self.cache.retain(|(k, _)| *k != key);
        self.cache.push((key, v.clone()));
        if self.cache.len() > CACHE {
            self.cache.remove(0);
        }
        v
    }

    /// Takes the results that arrived from threads into the cache.
    fn poll(&mut self) {
        while let Ok((key, entry)) = self.rx.try_recv() {
            self.running.retain(|k| *k != key);
            self.insert(key, entry);
        }
    }

    /// Whether some space is being computed.
    pub fn busy(&self) -> bool {
        !self.running.is_empty()
    }

    /// The result for `key` (of triangulation `t`): cached, or (with `request`) requested
    /// from a worker; the last shown result is returned as stale meanwhile.
    pub fn get(&mut self, key: ReportKey, t: &SceneTriangulation, request: bool) -> Shown<T> {
        self.work_slice();
        if let Some(e) = self.cached(&key) {
            self.shown = Some(e.clone());
            return Shown {
                entry: Some(e),
                current: true,
            };
        }
        if request && !self.running.contains(&key) && self.running.len() < PARALLEL {
            self.running.push(key.clone());
            if self.sliced {
                let (n, r) = (key.2, key.3);
                let job: Box<dyn Job<T>> = match self.start {
                    Some(start) => start(t, n, r),
                    None => Box::new(AtOnce {
                        compute: self.compute,
                        input: Some((t.clone(), n, r)),
                    }),
                };
                self.jobs.push((key, job));
                return Shown {
                    entry: self.shown.clone(),
                    current: false,
                };
            }
            let tx = self.tx.clone();
            let t = t.clone();
            let (compute, failed) = (self.compute, self.failed);
            // (The browser slices instead: see above; a thread there would not start.)
            #[cfg(target_arch = "wasm32")]
            let spawn = |f: Box<dyn FnOnce()>| f();
            #[cfg(not(target_arch = "wasm32"))]
            let spawn = |f: Box<dyn FnOnce() + Send>| {
                std::thread::spawn(f);
            };
            spawn(Box::new(move || {
                let (n, r) = (key.2, key.3);
                let entry =
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| compute(&t, n, r)))
                        .unwrap_or_else(|_| failed());
                // The editor may be gone; then nobody needs the result.
                let _ = tx.send((key, entry));
            }));
        }
        Shown {
            entry: self.shown.clone(),
            current: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliced_dimension_equals_the_threaded_one() {
        // What the browser does: the analysis advances a slice per frame (per `get`), and
        // the panel sees "computing…" until it is done; the result is the thread's.
        let t = crate::picture::figures::theorem11_example(false).expect("the example scene");
        for (n, r) in [(2, 1), (9, 4)] {
            let key: ReportKey = (
                t.points.clone(),
                t.effective_triangles().expect("a mesh"),
                n,
                r,
            );
            let mut w = DimensionWorker::default();
            w.slice_between_frames();
            let first = w.get(key.clone(), &t, true);
            assert!(!first.current && w.busy(), "started, not done");
            let mut frames = 1;
            let shown = loop {
                let s = w.get(key.clone(), &t, true);
                if s.current {
                    break s;
                }
                frames += 1;
                assert!(frames < 100_000, "the sliced analysis does not finish");
            };
            assert!(!w.busy());
            let sliced = shown.entry.expect("a result");
            let direct = ReportEntry::compute(&t, n, r);
            let (a, b) = (
                sliced.report.as_ref().expect("a report"),
                direct.report.as_ref().expect("a report"),
            );
            assert_eq!(a.dimension(), b.dimension(), "n={n} r={r}");
            assert_eq!(sliced.free, direct.free, "n={n} r={r}");
            if (n, r) == (2, 1) {
                assert_eq!(a.dimension(), 7, "Morgan–Scott in its special position");
            }
        }
    }

    #[test]
    fn slices_are_a_quarter_of_the_frame_interval_within_bounds() {
        let ms = Duration::from_millis;
        assert_eq!(slice_budget(None), SLICE);
        // 60 frames a second: the least slice.
        assert_eq!(slice_budget(Some(ms(16))), SLICE);
        assert_eq!(slice_budget(Some(ms(100))), ms(25));
        // A frame a second (software WebGL on a busy machine): the most.
        assert_eq!(slice_budget(Some(ms(1000))), MAX_SLICE);
        assert_eq!(slice_budget(Some(Duration::ZERO)), SLICE);
    }

    #[test]
    fn a_sliced_size_error_arrives_as_the_message() {
        let t = crate::picture::figures::theorem11_example(false).expect("the example scene");
        // 7 triangles of degree 300: 318 157 local ordinates, above the exact limit.
        let key: ReportKey = (t.points.clone(), t.effective_triangles().unwrap(), 300, 1);
        let mut w = DimensionWorker::default();
        w.slice_between_frames();
        w.get(key.clone(), &t, true);
        let s = w.get(key, &t, true);
        let e = s.entry.unwrap_or_else(|| panic!("not done: {w:?}"));
        let msg = e.report.as_ref().expect_err("too large");
        assert!(msg.contains("318157") && msg.contains("limit"), "{msg}");
    }
}
