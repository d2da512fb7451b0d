//! Dubins and Reeds–Shepp spaces: against an independent Dubins implementation (the
//! `dubins_paths` crate), against each other, through the state-space conformance suite,
//! and under piano-sampling's geometric planners.

use dubins_paths::f64::{DubinsPath as Oracle, PosRot};
use piano_cspace::conformance::check_space;
use piano_cspace::{Se2, StateSpace, seeded_rng};
use piano_kinodynamic::{DubinsSpace, ReedsSheppSpace};
use rand::RngExt;
use std::f64::consts::PI;

fn random_pose(rng: &mut impl rand::Rng, r: f64) -> Se2 {
    Se2::new(
        rng.random_range(-r..r),
        rng.random_range(-r..r),
        rng.random_range(-PI..PI),
    )
}

#[test]
fn dubins_lengths_agree_with_an_independent_implementation() {
    let mut rng = seeded_rng(21);
    for i in 0..5000 {
        let rho = [0.5, 1.0, 1.732, 3.0][i % 4];
        let (a, b) = (random_pose(&mut rng, 8.0), random_pose(&mut rng, 8.0));
        let ours = piano_kinodynamic::dubins::shortest(&a, &b, rho);
        let theirs = Oracle::shortest_from(
            PosRot::from_floats(a.x, a.y, a.theta),
            PosRot::from_floats(b.x, b.y, b.theta),
            rho,
        )
        .unwrap();
        assert!(
            (ours.length() - theirs.length()).abs() < 1e-6 * (1.0 + theirs.length()),
            "{a:?} → {b:?}, ρ = {rho}: piano {} ({:?}), dubins_paths {}",
            ours.length(),
            ours.word,
            theirs.length()
        );
        let end = ours.end();
        assert!((end.x - b.x).abs() < 1e-7 && (end.y - b.y).abs() < 1e-7);
    }
}

#[test]
fn reeds_shepp_is_never_longer_than_dubins_and_is_symmetric() {
    let mut rng = seeded_rng(22);
    let mut shorter = 0;
    for i in 0..4000 {
        let rho = [0.7, 1.0, 2.0][i % 3];
        let (a, b) = (random_pose(&mut rng, 6.0), random_pose(&mut rng, 6.0));
        let rs = piano_kinodynamic::reeds_shepp::shortest(&a, &b, rho);
        let du = piano_kinodynamic::dubins::shortest(&a, &b, rho);
        assert!(
            rs.length() <= du.length() + 1e-9,
            "{a:?} → {b:?}: RS {} > Dubins {}",
            rs.length(),
            du.length()
        );
        let back = piano_kinodynamic::reeds_shepp::shortest(&b, &a, rho);
        assert!((rs.length() - back.length()).abs() < 1e-7 * (1.0 + rs.length()));
        let euclid = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt();
        assert!(rs.length() >= euclid - 1e-9);
        let end = rs.end();
        assert!((end.x - b.x).abs() < 1e-7 && (end.y - b.y).abs() < 1e-7);
        if rs.length() < du.length() - 1e-6 {
            shorter += 1;
        }
    }
    // Reversing helps often.
    assert!(
        shorter > 1000,
        "reverse gear shortened only {shorter} of 4000 paths"
    );
}

#[test]
fn reeds_shepp_space_passes_the_conformance_suite() {
    for (seed, rho) in [(1, 1.0), (2, 0.4), (3, 2.5)] {
        let space = ReedsSheppSpace::new([-10.0, -5.0], [10.0, 5.0], rho).unwrap();
        check_space(&space, seed, 400).unwrap_or_else(|f| panic!("ρ = {rho}: {f}"));
    }
}

#[test]
fn dubins_space_is_a_quasi_metric_and_otherwise_conforms() {
    let space = DubinsSpace::new([-10.0, -10.0], [10.0, 10.0], 1.0).unwrap();
    // The suite's symmetry axiom is the one property a forward-only car breaks.
    let failure = check_space(&space, 4, 400).unwrap_err();
    assert_eq!(failure.property, "symmetry", "{failure}");
    // The other properties, directed: triangle inequality, geodesic interpolation, near
    // samples within reach, extent.
    let mut rng = seeded_rng(5);
    let mut geodesic_checks = 0;
    for _ in 0..2000 {
        let (a, b, c) = (
            space.sample_uniform(&mut rng),
            space.sample_uniform(&mut rng),
            space.sample_uniform(&mut rng),
        );
        let (dab, dbc, dac) = (
            space.distance(&a, &b),
            space.distance(&b, &c),
            space.distance(&a, &c),
        );
        assert!(dac <= dab + dbc + 1e-7);
        assert!(dab <= space.maximum_extent());
        let t = rng.random_range(0.0..1.0);
        let x = space.interpolate(&a, &b, t);
        // Geodesic where the path stays in the box (interpolation clamps into the bounds).
        if space.path(&a, &b).sample(t * dab) == x {
            let (dax, dxb) = (space.distance(&a, &x), space.distance(&x, &b));
            assert!(
                (dax - t * dab).abs() < 1e-6 * (1.0 + dab),
                "t = {t}, {a:?} → {b:?}: {dax} vs {}",
                t * dab
            );
            assert!(
                (dxb - (1.0 - t) * dab).abs() < 1e-6 * (1.0 + dab),
                "t = {t}, {a:?} → {b:?}"
            );
            geodesic_checks += 1;
        }
        let near = space.sample_uniform_near(&a, 0.5, &mut rng);
        assert!(space.distance(&a, &near) <= 0.5 + 1e-9);
    }
    assert!(geodesic_checks > 1000, "{geodesic_checks}");
}

/// Geometric planners on the curvature-constrained spaces need a scene's car (the
/// `collision` feature).
#[cfg(feature = "collision")]
mod geometric {
    use super::*;
    use piano_collision::scene::{Robot, Scene};
    use piano_cspace::problem::PlanningProblem;
    use piano_cspace::validity::SpaceInformation;
    use piano_sampling::{Planner, Rrt, RrtConnect, Termination};
    use std::sync::Arc;

    /// A polygon car in the parking lot, planned by geometric planners in a Dubins or
    /// Reeds–Shepp space; the path is re-checked along the car's curves at 10× resolution.
    fn plan_geometric<S: StateSpace<State = Se2> + Clone + 'static>(
        space: S,
        planner: &mut dyn Planner<S>,
    ) -> usize {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/kinodynamic/parking_lot.scene.json");
        let scene = Scene::load(&path).unwrap();
        let Robot::Polygon(robot) = scene.robot() else {
            panic!()
        };
        let si = Arc::new(SpaceInformation::new(
            space.clone(),
            Arc::new(robot.clone()),
        ));
        let problem = PlanningProblem::new(
            si.clone(),
            Se2::new(3.0, 3.0, 0.0),
            Se2::new(14.0, 17.0, PI / 2.0),
        );
        let mut solved = 0;
        for seed in 1..=3 {
            let outcome = planner.solve(
                &problem,
                &mut Termination::iterations(20_000),
                &mut seeded_rng(seed),
            );
            if let Some(p) = outcome.path.filter(|_| outcome.status.is_exact()) {
                assert!(
                    si.at_resolution(si.resolution() / 10.0).check_path(&p),
                    "seed {seed}"
                );
                assert!(space.distance(p.last().unwrap(), &Se2::new(14.0, 17.0, PI / 2.0)) < 1e-9);
                solved += 1;
            }
        }
        solved
    }

    #[test]
    fn geometric_planners_run_unchanged_on_dubins_and_reeds_shepp_spaces() {
        let rho = 1.0 / 0.6f64.tan();
        let dubins = DubinsSpace::new([0.0, 0.0], [28.0, 20.0], rho).unwrap();
        assert!(plan_geometric(dubins.clone(), &mut Rrt::new(Default::default())) >= 2);
        let rs = ReedsSheppSpace::new([0.0, 0.0], [28.0, 20.0], rho).unwrap();
        assert!(plan_geometric(rs.clone(), &mut Rrt::new(Default::default())) >= 2);
        // RRT-Connect's goal tree is traversed backwards: a valid Reeds–Shepp path still.
        assert!(plan_geometric(rs, &mut RrtConnect::new(Default::default())) >= 2);
    }
}

/// The module page's example of why the Euclidean metric misleads: the pose 1 to the left
/// with the same heading (ρ = 1) is at Euclidean distance 1, but a forward-only car needs
/// a loop (LSL: a quarter turn, 1 straight, three quarters, 2π + 1), and with reverse it
/// is a four-arc parallel-parking manoeuvre of length ≈ 2.636.
#[test]
fn side_step_example_of_the_module_page() {
    let o = Se2::new(0.0, 0.0, 0.0);
    let side = Se2::new(0.0, 1.0, 0.0);
    let du = piano_kinodynamic::dubins::shortest(&o, &side, 1.0);
    assert!((du.length() - (2.0 * PI + 1.0)).abs() < 1e-9, "{du:?}");
    let rs = piano_kinodynamic::reeds_shepp::shortest(&o, &side, 1.0);
    assert!((rs.length() - 2.636).abs() < 1e-3, "{rs:?}");
    let end = rs.end();
    assert!(end.x.abs() < 1e-9 && (end.y - 1.0).abs() < 1e-9 && end.theta.abs() < 1e-9);
    // Straight ahead costs what it costs in the plane.
    let ahead = Se2::new(3.0, 0.0, 0.0);
    assert!((piano_kinodynamic::dubins::shortest(&o, &ahead, 1.0).length() - 3.0).abs() < 1e-12);
}

/// Reeds–Shepp optimality against an independent reference: OMPL 2.0.1's
/// `ReedsSheppStateSpace::distance` on 1 200 seeded pairs (three turning radii, a quarter of
/// the pairs close together), stored in `fixtures/kinodynamic/reeds_shepp_ompl.csv` by
/// `make_reeds_shepp_reference.py`. piano's shortest word must have OMPL's length (neither
/// longer: a missed word; nor shorter: an invalid one) and end at the goal.
#[test]
fn reeds_shepp_lengths_equal_ompls() {
    let text = include_str!("../../../fixtures/kinodynamic/reeds_shepp_ompl.csv");
    let mut checked = 0;
    for (line_no, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.starts_with("rho") || line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|x| {
                x.parse()
                    .unwrap_or_else(|e| panic!("line {}: {e}", line_no + 1))
            })
            .collect();
        let (rho, a, b, expected) = (
            v[0],
            Se2::new(v[1], v[2], v[3]),
            Se2::new(v[4], v[5], v[6]),
            v[7],
        );
        let ours = piano_kinodynamic::reeds_shepp::shortest(&a, &b, rho);
        assert!(
            (ours.length() - expected).abs() < 1e-6 * (1.0 + expected),
            "line {}: {a:?} → {b:?}, ρ = {rho}: piano {} , OMPL {expected}",
            line_no + 1,
            ours.length()
        );
        let end = ours.end();
        assert!(
            (end.x - b.x).abs() < 1e-7 && (end.y - b.y).abs() < 1e-7,
            "line {}: the word ends at {end:?}, not {b:?}",
            line_no + 1
        );
        checked += 1;
    }
    assert_eq!(checked, 1200);
}
