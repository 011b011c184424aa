//! The exact dimension of the active space S_n^r computed off the UI thread.
//!
//! The exact rank ([`SplineSpace::exact_report`]) is fraction-free elimination on big
//! integers; within the core's size limit
//! ([`blossom::triangle::dimension::MAX_EXACT_ORDINATES`], the same limit as `blossom
//! dimension`) it may still take seconds. Each (mesh, n, r) is computed once on a worker
//! thread (`std::thread` with a channel back); the results are cached by that key (the last
//! [`CACHE`] spaces), so toggling r back and forth is instant. While a space is computed the
//! panel shows "computing…" and keeps the previous result greyed.

use crate::document::SceneTriangulation;
use crate::format::Num;
use blossom::triangle::dimension::{DimensionReport, SplineSpace};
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
    fn compute(t: &SceneTriangulation, n: usize, r: usize) -> ReportEntry {
        let report = t
            .exact_mesh()
            .map_err(|e| e.to_string())
            .and_then(|m| SplineSpace::new(m, n, r).map_err(|e| e.to_string()))
            .and_then(|s| s.exact_report().map_err(|e| e.to_string()));
        let free = report.as_ref().ok().map(crate::picture::editor::free_flags);
        ReportEntry { report, free }
    }
}

/// What the panel shows for the active space.
#[derive(Debug, Clone)]
pub struct ReportView {
    /// The current space's result, or (while it is computed) the last one shown, if any.
    pub entry: Option<Arc<ReportEntry>>,
    /// Whether `entry` belongs to the current (mesh, n, r); false: stale, greyed.
    pub current: bool,
}

/// Cache, running workers and the channel they answer on.
#[derive(Debug)]
pub(super) struct DimensionWorker {
    cache: Vec<(ReportKey, Arc<ReportEntry>)>,
    running: Vec<ReportKey>,
    shown: Option<Arc<ReportEntry>>,
    tx: Sender<(ReportKey, ReportEntry)>,
    rx: Receiver<(ReportKey, ReportEntry)>,
}

impl Default for DimensionWorker {
    fn default() -> Self {
        let (tx, rx) = channel();
        DimensionWorker {
            cache: Vec::new(),
            running: Vec::new(),
            shown: None,
            tx,
            rx,
        }
    }
}

impl DimensionWorker {
    /// Takes the results that arrived into the cache.
    fn poll(&mut self) {
        while let Ok((key, entry)) = self.rx.try_recv() {
            self.running.retain(|k| *k != key);
            self.cache.retain(|(k, _)| *k != key);
            self.cache.push((key, Arc::new(entry)));
            if self.cache.len() > CACHE {
                self.cache.remove(0);
            }
        }
    }

    /// Whether some space is being computed.
    pub fn busy(&self) -> bool {
        !self.running.is_empty()
    }

    /// The result for `key` (of triangulation `t`): cached, or (with `request`) requested
    /// from a worker; the last shown result is returned as stale meanwhile.
    pub fn get(&mut self, key: ReportKey, t: &SceneTriangulation, request: bool) -> ReportView {
        self.poll();
        if let Some((_, e)) = self.cache.iter().find(|(k, _)| *k == key) {
            self.shown = Some(e.clone());
            return ReportView {
                entry: Some(e.clone()),
                current: true,
            };
        }
        if request && !self.running.contains(&key) && self.running.len() < PARALLEL {
            self.running.push(key.clone());
            let tx = self.tx.clone();
            let t = t.clone();
            // In the browser there are no threads: the result is computed at once.
            #[cfg(target_arch = "wasm32")]
            let spawn = |f: Box<dyn FnOnce()>| f();
            #[cfg(not(target_arch = "wasm32"))]
            let spawn = |f: Box<dyn FnOnce() + Send>| {
                std::thread::spawn(f);
            };
            spawn(Box::new(move || {
                let (n, r) = (key.2, key.3);
                let entry = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    ReportEntry::compute(&t, n, r)
                }))
                .unwrap_or_else(|_| ReportEntry {
                    report: Err("the exact dimension could not be computed".into()),
                    free: None,
                });
                // The editor may be gone; then nobody needs the result.
                let _ = tx.send((key, entry));
            }));
        }
        ReportView {
            entry: self.shown.clone(),
            current: false,
        }
    }
}
