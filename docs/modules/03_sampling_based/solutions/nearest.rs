//! Exercise 3.2 — the nearest neighbour, in the space's own metric.
//!
//! RRT's Voronoi bias comes from one question asked thousands of times: which tree state
//! is nearest to the sample? The answer must use the configuration space's distance —
//! wrap-around and weights included — or the tree grows the wrong way. Write the linear
//! scan (the reference every faster structure, such as piano's GNAT, is tested against);
//! break ties by the smaller index so that results are reproducible.
//!
//! Reference solution.

use piano_cspace::StateSpace;

/// The index of the state of `states` nearest to `query` (the first among equals), or
/// `None` when there are none.
pub fn nearest<S: StateSpace>(space: &S, states: &[S::State], query: &S::State) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, s) in states.iter().enumerate() {
        let d = space.distance(query, s);
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::nearest;
    use piano_cspace::{SE2Space, Se2, StateSpace, TorusSpace, seeded_rng};
    use piano_sampling::nn::{LinearNearest, NearestNeighbors};

    #[test]
    fn empty_set_has_no_nearest() {
        let t = TorusSpace::<2>;
        assert_eq!(nearest(&t, &[], &[0.0, 0.0]), None);
    }

    #[test]
    fn wrap_around_counts() {
        // On the torus, 3.1 is close to −3.1; a Euclidean scan would pick 0.5.
        let t = TorusSpace::<2>;
        let states = [[0.5, 0.0], [-3.1, 0.0]];
        assert_eq!(nearest(&t, &states, &[3.1, 0.0]), Some(1));
    }

    #[test]
    fn ties_go_to_the_first() {
        let se2 = SE2Space::new([-5.0; 2], [5.0; 2]);
        let states = [Se2::new(1.0, 0.0, 0.0), Se2::new(-1.0, 0.0, 0.0)];
        assert_eq!(nearest(&se2, &states, &Se2::new(0.0, 0.0, 0.0)), Some(0));
    }

    #[test]
    fn agrees_with_piano_on_random_se2_states() {
        let se2 = SE2Space::new([-5.0; 2], [5.0; 2]);
        let mut rng = seeded_rng(9);
        let states: Vec<Se2> = (0..300).map(|_| se2.sample_uniform(&mut rng)).collect();
        let mut reference = LinearNearest::<SE2Space>::new();
        for (i, s) in states.iter().enumerate() {
            reference.add(&se2, *s, i);
        }
        for _ in 0..200 {
            let q = se2.sample_uniform(&mut rng);
            assert_eq!(nearest(&se2, &states, &q), reference.nearest(&se2, &q).map(|(i, _)| i));
        }
    }
}
