//! What the editor derives from the active space S_n^r off the UI thread: its exact
//! dimension, and the least-change projector that a drag applies.
//!
//! The exact rank ([`SplineSpace::exact_report`]) is sparse elimination modulo primes or
//! fraction-free elimination on big integers; within the core's size limit
//! ([`blossom::triangle::dimension::MAX_EXACT_ORDINATES`], the same limit as `blossom
//! dimension`) it may still take seconds. The projector ([`SplineSpace::projector`], a
//! sparse QR factorisation) takes milliseconds on the examples and up to a fraction of a
//! second on a thousand triangles. Each (mesh, n, r) is computed once on a worker thread
//! (`std::thread` with a channel back; in the browser, at once); the results are cached by
//! that key (the last [`CACHE`] spaces), so toggling r back and forth is instant. While a
//! space is computed the panel shows "computing…" and keeps the previous result greyed.

use crate::document::SceneTriangulation;
use crate::format::Num;
use blossom::triangle::dimension::{DimensionReport, Projector, SplineSpace};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};

/// (exact vertex coordinates, triangles, n, r): what the exact dimension depends on.
pub(super) type ReportKey = (Vec<Vec<Num>>, Vec<[usize; 3]>, usize, usize);

/// How many spaces the cache keeps.
pub const CACHE: usize = 16;
/// How many spaces are computed at the same time at most (the others wait their turn).
const PARALLEL: usize = 2;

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
#[derive(Debug)]
pub(super) struct SpaceWorker<T> {
    cache: Vec<(ReportKey, Arc<T>)>,
    running: Vec<ReportKey>,
    shown: Option<Arc<T>>,
    tx: Sender<(ReportKey, T)>,
    rx: Receiver<(ReportKey, T)>,
    compute: Compute<T>,
    failed: fn() -> T,
}

/// The exact dimension of each space.
pub(super) type DimensionWorker = SpaceWorker<ReportEntry>;
/// The projector of each space.
pub(super) type ProjectorWorker = SpaceWorker<Result<Projector, String>>;

impl Default for DimensionWorker {
    fn default() -> Self {
        SpaceWorker::new(ReportEntry::compute, ReportEntry::failed)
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

    /// Takes the results that arrived into the cache.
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
        if let Some(e) = self.cached(&key) {
            self.shown = Some(e.clone());
            return Shown {
                entry: Some(e),
                current: true,
            };
        }
        if request && !self.running.contains(&key) && self.running.len() < PARALLEL {
            self.running.push(key.clone());
            let tx = self.tx.clone();
            let t = t.clone();
            let (compute, failed) = (self.compute, self.failed);
            // In the browser there are no threads: the result is computed at once.
            #[cfg(target_arch = "wasm32")]
            let spawn = |f: Box<dyn FnOnce()>| f();
            #[cfg(not(target_arch = "wasm32"))]
            type Job = Box<dyn FnOnce() + Send>;
            #[cfg(not(target_arch = "wasm32"))]
            let spawn = |f: Job| {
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
