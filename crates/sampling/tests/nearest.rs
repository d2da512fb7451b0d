//! The GNAT returns exactly what the linear scan returns, on R³, SE(2) and SE(3) data
//! (wrap-around and weights included), for nearest, k-nearest and radius queries, while
//! it grows one state at a time.

use piano_cspace::{RealVectorSpace, SE2Space, SE3Space, StateSpace, TorusSpace, seeded_rng};
use piano_sampling::gnat::{Gnat, GnatParams};
use piano_sampling::nn::{LinearNearest, NearestNeighbors};
use proptest::prelude::*;

fn agree<S: StateSpace>(
    space: &S,
    seed: u64,
    n: usize,
    queries: usize,
    k: usize,
    params: GnatParams,
) -> Result<(), TestCaseError> {
    let mut rng = seeded_rng(seed);
    let mut gnat = Gnat::<S>::new(params);
    let mut linear = LinearNearest::<S>::new();
    let mut a = Vec::new();
    let mut b = Vec::new();
    let mut states: Vec<S::State> = Vec::with_capacity(n);
    for id in 0..n {
        // Half the states clustered near earlier ones, as in a growing tree: the state
        // nearest to a random sample is extended by a short random step (RRT's pattern,
        // which piles states up along the tree and stresses the GNAT's pivots).
        let s = if id > 0 && id % 2 == 0 {
            let (near, _) = linear
                .nearest(space, &space.sample_uniform(&mut rng))
                .unwrap();
            space.sample_uniform_near(&states[near], 0.05 * space.maximum_extent(), &mut rng)
        } else {
            space.sample_uniform(&mut rng)
        };
        states.push(s.clone());
        gnat.add(space, s.clone(), id);
        linear.add(space, s, id);
        if id % 97 == 0 || id == n - 1 {
            for _ in 0..queries {
                let q = space.sample_uniform(&mut rng);
                prop_assert_eq!(gnat.nearest(space, &q), linear.nearest(space, &q));
                gnat.k_nearest(space, &q, k, &mut a);
                linear.k_nearest(space, &q, k, &mut b);
                prop_assert_eq!(&a, &b);
                let r = 0.15 * space.maximum_extent();
                gnat.within_radius(space, &q, r, &mut a);
                linear.within_radius(space, &q, r, &mut b);
                prop_assert_eq!(&a, &b);
            }
        }
    }
    prop_assert_eq!(gnat.len(), n);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn gnat_equals_linear_on_r3(seed in any::<u64>(), k in 1usize..12) {
        agree(&RealVectorSpace::new([0.0; 3], [1.0, 2.0, 3.0]).unwrap(), seed, 1500, 5, k, GnatParams::default())?;
    }

    #[test]
    fn gnat_equals_linear_on_se2(seed in any::<u64>(), k in 1usize..12) {
        agree(&SE2Space::new([-5.0; 2], [5.0; 2]), seed, 1500, 5, k, GnatParams { degree: 4, max_leaf: 8 })?;
    }

    #[test]
    fn gnat_equals_linear_on_se3(seed in any::<u64>(), k in 1usize..12) {
        agree(&SE3Space::new([-1.0; 3], [1.0; 3]), seed, 1500, 5, k, GnatParams::default())?;
    }

    #[test]
    fn gnat_equals_linear_on_torus(seed in any::<u64>(), k in 1usize..6) {
        agree(&TorusSpace::<3>, seed, 800, 5, k, GnatParams { degree: 3, max_leaf: 5 })?;
    }
}
