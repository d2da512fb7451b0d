//! The search tree the tree planners grow: states, parent links and a nearest-neighbour
//! index over the states.

use crate::nn::NearestNeighbors;
use crate::planner::PlannerGraph;
use crate::record::Recorder;
use piano_cspace::StateSpace;

/// A tree of states rooted at its first state.
pub struct Tree<S: StateSpace> {
    /// The states, in the order they were added.
    pub states: Vec<S::State>,
    /// Each state's parent (`None` for roots).
    pub parents: Vec<Option<usize>>,
    /// The nearest-neighbour index over `states` (ids are indices into `states`).
    pub nn: Box<dyn NearestNeighbors<S>>,
    /// Where additions are recorded, and this tree's label in the log (`None`: not
    /// recording, the default).
    pub recorder: Option<(Recorder<S::State>, u32)>,
}

impl<S: StateSpace> Tree<S> {
    /// An empty tree using this index.
    pub fn new(nn: Box<dyn NearestNeighbors<S>>) -> Self {
        Self {
            states: Vec::new(),
            parents: Vec::new(),
            nn,
            recorder: None,
        }
    }

    /// Adds a state under `parent` (or as a root) and returns its index.
    pub fn add(&mut self, space: &S, state: S::State, parent: Option<usize>) -> usize {
        let id = self.states.len();
        if let Some((r, tree)) = &self.recorder {
            r.add(*tree, id, parent, state.clone());
        }
        self.nn.add(space, state.clone(), id);
        self.states.push(state);
        self.parents.push(parent);
        id
    }

    /// The number of states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether the tree is empty.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The states from the root to `id`.
    pub fn path_to(&self, mut id: usize) -> Vec<S::State> {
        let mut out = vec![self.states[id].clone()];
        while let Some(p) = self.parents[id] {
            out.push(self.states[p].clone());
            id = p;
        }
        out.reverse();
        out
    }

    /// Removes every state.
    pub fn clear(&mut self) {
        if let Some((r, tree)) = &self.recorder {
            r.clear_tree(*tree);
        }
        self.states.clear();
        self.parents.clear();
        self.nn.clear();
    }

    /// Appends this tree to a drawing graph with the given label.
    pub fn append_to(&self, graph: &mut PlannerGraph<S::State>, label: u32) {
        let base = graph.states.len();
        for (i, s) in self.states.iter().enumerate() {
            graph.states.push(s.clone());
            graph.labels.push(label);
            if let Some(p) = self.parents[i] {
                graph.edges.push((base + p, base + i));
            }
        }
    }
}
