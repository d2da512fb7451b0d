//! Recording a planner's growth as an event log, for animations (`piano plan --animate`).
//!
//! A planner that supports recording holds an optional [`Recorder`]; when it is `None`
//! (the default) recording costs one untaken branch per added state. When it is set, the
//! planner appends one [`GraphEvent`] per change of its graph, in the order the changes
//! happen: a state added under its parent, a state given a new parent (RRT*'s rewiring),
//! states removed (pruning), and each improvement of the best path. Roadmaps and the batch
//! planners' trees (PRM, PRM*, Lazy PRM, FMT*, BIT*) add their states without a parent
//! and their edges as links, which can go again (a failed lazy check, a new search, a
//! rewiring). Vertices are named
//! by a serial number that stays fixed while the planner renumbers its own arrays.
//!
//! ```
//! use piano_collision::scene::Scene;
//! use piano_cspace::seeded_rng;
//! use piano_sampling::record::{GraphEvent, Recorder};
//! use piano_sampling::{Planner, Rrt, Termination};
//!
//! let scene = Scene::parse(r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
//!     "robot": {"type": "point"}, "start": [1, 1], "goal": [9, 9]}"#, "free", None).unwrap();
//! let problem = scene.r2_problem().unwrap();
//! let mut planner = Rrt::new(Default::default());
//! let recorder = Recorder::new();
//! assert!(planner.set_recorder(Some(recorder.clone())));
//! let out = planner.solve(&problem, &mut Termination::iterations(200), &mut seeded_rng(1));
//! let events = recorder.take();
//! let added = events.iter().filter(|e| matches!(e, GraphEvent::Add { .. })).count();
//! assert_eq!(added, out.stats.graph_states); // one event per state of the final tree
//! ```

use piano_cspace::Real;
use std::sync::{Arc, Mutex, PoisonError};

/// One change of a planner's graph.
#[derive(Clone, Debug, PartialEq)]
pub enum GraphEvent<State> {
    /// A state joined tree `tree` (0 the start tree, 1 the goal tree) under `parent`
    /// (`None` for a root).
    Add {
        /// The new vertex's serial number (0, 1, 2, ... in the order of adding).
        id: usize,
        /// The parent's serial number.
        parent: Option<usize>,
        /// Which tree.
        tree: u32,
        /// The state.
        state: State,
    },
    /// Vertex `id` now hangs from `parent` (RRT*'s rewiring).
    Rewire {
        /// The rewired vertex.
        id: usize,
        /// Its new parent.
        parent: usize,
    },
    /// Vertex `id` left the graph (pruning, or the tree was cleared).
    Remove {
        /// The removed vertex.
        id: usize,
    },
    /// An edge between vertices `a` and `b` appeared (a roadmap edge, or a batch
    /// planner's tree edge from parent `a` to child `b`).
    Link {
        /// One end (the parent, for a tree edge).
        a: usize,
        /// The other end.
        b: usize,
    },
    /// The edge between `a` and `b` went away (the same pair as its [`GraphEvent::Link`]).
    Unlink {
        /// One end.
        a: usize,
        /// The other end.
        b: usize,
    },
    /// A new best path to the goal, start first, and its cost.
    Best {
        /// The path's states.
        path: Vec<State>,
        /// Its cost under the planner's objective.
        cost: Real,
    },
}

/// The log behind a [`Recorder`]: the events and, per tree, the serial number of each
/// index of the planner's own arrays.
#[derive(Debug)]
struct Log<State> {
    events: Vec<GraphEvent<State>>,
    serials: Vec<Vec<usize>>,
    next: usize,
    /// Whether events are kept (false: only the counts, for progress lines).
    keep: bool,
    /// The last best cost recorded.
    best: Option<Real>,
}

/// What a [`Recorder`] has seen so far, for a progress line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GrowthSummary {
    /// States in the planner's graph now (added and not removed).
    pub states: usize,
    /// The best cost recorded so far (`None`: no path yet).
    pub best_cost: Option<Real>,
}

/// A shared handle on an event log; clones append to the same log.
#[derive(Debug)]
pub struct Recorder<State>(Arc<Mutex<Log<State>>>);

impl<State> Clone for Recorder<State> {
    fn clone(&self) -> Self {
        Recorder(Arc::clone(&self.0))
    }
}

impl<State> Default for Recorder<State> {
    fn default() -> Self {
        Self::new()
    }
}

impl<State> Recorder<State> {
    /// An empty log.
    pub fn new() -> Self {
        Self::with_events(true)
    }

    /// A recorder that keeps no events, only what [`Recorder::summary`] reports (the
    /// graph's size and the best cost, for a live progress line).
    pub fn counting() -> Self {
        Self::with_events(false)
    }

    fn with_events(keep: bool) -> Self {
        Recorder(Arc::new(Mutex::new(Log {
            events: Vec::new(),
            serials: Vec::new(),
            next: 0,
            keep,
            best: None,
        })))
    }

    /// The graph's size now and the best cost so far.
    pub fn summary(&self) -> GrowthSummary {
        self.with(|log| GrowthSummary {
            states: log.serials.iter().map(Vec::len).sum(),
            best_cost: log.best,
        })
    }

    fn with<R>(&self, f: impl FnOnce(&mut Log<State>) -> R) -> R {
        // A panic while recording leaves a log of whole events: keep using it.
        let mut log = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        f(&mut log)
    }

    /// Records that the planner's tree `tree` got `state` at index `index` under the
    /// state at index `parent` of the same tree. Indices must be added in order
    /// (0, 1, 2, ... per tree), as the planners' arrays grow.
    pub fn add(&self, tree: u32, index: usize, parent: Option<usize>, state: State) {
        self.with(|log| {
            let t = tree as usize;
            if log.serials.len() <= t {
                log.serials.resize_with(t + 1, Vec::new);
            }
            debug_assert_eq!(index, log.serials[t].len(), "indices are added in order");
            let id = log.next;
            log.next += 1;
            let parent = parent.map(|p| log.serials[t][p]);
            log.serials[t].push(id);
            if !log.keep {
                return;
            }
            log.events.push(GraphEvent::Add {
                id,
                parent,
                tree,
                state,
            });
        });
    }

    /// Records that index `index` of tree `tree` now hangs from index `parent`.
    pub fn rewire(&self, tree: u32, index: usize, parent: usize) {
        self.with(|log| {
            let s = &log.serials[tree as usize];
            let (id, parent) = (s[index], s[parent]);
            if log.keep {
                log.events.push(GraphEvent::Rewire { id, parent });
            }
        });
    }

    /// Records an edge between indices `a` and `b` of tree `tree`.
    pub fn link(&self, tree: u32, a: usize, b: usize) {
        self.with(|log| {
            let s = &log.serials[tree as usize];
            let (a, b) = (s[a], s[b]);
            if log.keep {
                log.events.push(GraphEvent::Link { a, b });
            }
        });
    }

    /// Records that the edge between indices `a` and `b` of tree `tree` went away.
    pub fn unlink(&self, tree: u32, a: usize, b: usize) {
        self.with(|log| {
            let s = &log.serials[tree as usize];
            let (a, b) = (s[a], s[b]);
            if log.keep {
                log.events.push(GraphEvent::Unlink { a, b });
            }
        });
    }

    /// Records that tree `tree` kept only the indices where `keep` is true and renumbered
    /// them in order (0, 1, ... over the kept ones).
    pub fn retain(&self, tree: u32, keep: &[bool]) {
        self.with(|log| {
            let t = tree as usize;
            let old = std::mem::take(&mut log.serials[t]);
            for (i, id) in old.into_iter().enumerate() {
                if keep.get(i).copied().unwrap_or(false) {
                    log.serials[t].push(id);
                } else if log.keep {
                    log.events.push(GraphEvent::Remove { id });
                }
            }
        });
    }

    /// Records that tree `tree` was emptied.
    pub fn clear_tree(&self, tree: u32) {
        self.with(|log| {
            if let Some(s) = log.serials.get_mut(tree as usize) {
                for id in std::mem::take(s) {
                    if log.keep {
                        log.events.push(GraphEvent::Remove { id });
                    }
                }
            }
        });
    }

    /// Records a new best path and its cost.
    pub fn best(&self, path: Vec<State>, cost: Real) {
        self.with(|log| {
            log.best = Some(cost);
            if log.keep {
                log.events.push(GraphEvent::Best { path, cost });
            }
        });
    }

    /// The number of events so far.
    pub fn len(&self) -> usize {
        self.with(|log| log.events.len())
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Takes the events recorded so far, leaving the log empty (serial numbers go on).
    pub fn take(&self) -> Vec<GraphEvent<State>> {
        self.with(|log| std::mem::take(&mut log.events))
    }
}
