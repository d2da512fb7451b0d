//! Simplification pipelines keep a valid path valid — in the checker's own terms, also
//! where the checker is discrete and a thin wall can slip between its samples — keep the
//! endpoints, never lengthen the path, and repeat themselves from the same seed.

use piano_cspace::{RealVectorSpace, Rng, StateSpace, seeded_rng};
use piano_sampling::Termination;
use piano_sampling::simplify::{
    MotionChecker, Pipeline, Routine, bspline_step_with, shortcut_greedy_with, simplify_with,
};
use rand::RngExt;

type P = [f64; 2];

/// A point in the square [0, 10]² among thin walls (axis-aligned rectangles 0.03 wide),
/// motions checked at discrete points `resolution` per unit of length: a motion can pass
/// a wall between two of its samples, and a motion's halves are sampled at other points
/// than the whole, so checking a half again can fail.
struct ThinWalls {
    space: RealVectorSpace<2>,
    walls: Vec<(P, P)>,
    resolution: f64,
}

impl ThinWalls {
    fn new(rng: &mut dyn Rng) -> Self {
        let walls = (0..25)
            .map(|_| {
                let (x, y) = (rng.random_range(0.5..9.5), rng.random_range(0.5..9.5));
                let len = rng.random_range(0.5..3.0);
                if rng.random_bool(0.5) {
                    ([x, y], [x + 0.03, y + len])
                } else {
                    ([x, y], [x + len, y + 0.03])
                }
            })
            .collect();
        Self {
            space: RealVectorSpace::new([0.0; 2], [10.0; 2]).unwrap(),
            walls,
            resolution: 4.0,
        }
    }

    fn free(&self, p: &P) -> bool {
        !self
            .walls
            .iter()
            .any(|(lo, hi)| (lo[0]..=hi[0]).contains(&p[0]) && (lo[1]..=hi[1]).contains(&p[1]))
    }
}

impl MotionChecker<RealVectorSpace<2>> for ThinWalls {
    fn space(&self) -> &RealVectorSpace<2> {
        &self.space
    }

    fn check_motion(&self, a: &P, b: &P) -> bool {
        let n = (self.space.distance(a, b) * self.resolution)
            .ceil()
            .max(1.0) as usize;
        (1..=n).all(|j| self.free(&self.space.interpolate(a, b, j as f64 / n as f64)))
    }
}

/// A random walk of 40 steps the checker accepts, from a free start.
fn walk(w: &ThinWalls, rng: &mut dyn Rng) -> Vec<P> {
    let mut path = vec![loop {
        let p = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
        if w.free(&p) {
            break p;
        }
    }];
    while path.len() < 40 {
        let last = *path.last().unwrap();
        let q = [
            (last[0] + rng.random_range(-1.5..1.5)).clamp(0.0, 10.0),
            (last[1] + rng.random_range(-1.5..1.5)).clamp(0.0, 10.0),
        ];
        if w.free(&q) && w.check_motion(&last, &q) {
            path.push(q);
        }
    }
    path
}

fn length(path: &[P]) -> f64 {
    path.windows(2)
        .map(|w| ((w[0][0] - w[1][0]).powi(2) + (w[0][1] - w[1][1]).powi(2)).sqrt())
        .sum()
}

fn pipelines() -> Vec<(&'static str, Pipeline)> {
    let ompl_like = Pipeline {
        straight_line_first: false,
        max_rounds: 5,
        routines: vec![
            Routine::Reduce {
                max_steps: 0,
                max_empty_steps: 0,
                range_ratio: 0.33,
            },
            Routine::RandomShortcut,
            Routine::BSpline {
                max_steps: 3,
                min_change: 0.01,
            },
        ],
    };
    vec![
        ("vamp", Pipeline::vamp()),
        ("reduce+random+bspline", ompl_like),
    ]
}

#[test]
fn pipelines_keep_paths_valid_for_a_discrete_checker_and_never_lengthen_them() {
    let mut rng = seeded_rng(7);
    let mut changed = 0;
    for case in 0..60 {
        let walls = ThinWalls::new(&mut rng);
        let path = walk(&walls, &mut rng);
        for (name, pipeline) in pipelines() {
            let mut p = path.clone();
            pipeline.run(
                &walls,
                &mut p,
                &mut Termination::time(10.0),
                &mut seeded_rng(case),
            );
            assert_eq!(
                (p[0], p[p.len() - 1]),
                (path[0], path[39]),
                "{name} #{case}"
            );
            assert!(
                p.windows(2).all(|s| walls.check_motion(&s[0], &s[1])),
                "{name} #{case}: a motion the checker refuses"
            );
            assert!(length(&p) <= length(&path) + 1e-9, "{name} #{case}: longer");
            changed += usize::from(p.len() < path.len());
            let mut again = path.clone();
            pipeline.run(
                &walls,
                &mut again,
                &mut Termination::time(10.0),
                &mut seeded_rng(case),
            );
            assert_eq!(p, again, "{name} #{case}: same seed, same path");
        }
        let mut p = path.clone();
        simplify_with(&walls, &mut p, &mut Termination::time(10.0), &mut rng);
        assert!(p.windows(2).all(|s| walls.check_motion(&s[0], &s[1])));
    }
    assert!(changed > 100, "the pipelines simplify: {changed} of 120");
}

/// VAMP's B-spline step as published: subdivide, move every other vertex where the two
/// new motions are valid, check nothing else. Here to show that the test below can fail.
fn unchecked_bspline_step(w: &ThinWalls, path: &mut Vec<P>) {
    let s = &w.space;
    let mut sub = Vec::new();
    for seg in path.windows(2) {
        sub.push(seg[0]);
        sub.push(s.interpolate(&seg[0], &seg[1], 0.5));
    }
    sub.push(*path.last().unwrap());
    let mut i = 2;
    while i + 1 < sub.len() {
        let t1 = s.interpolate(&sub[i], &sub[i - 1], 0.5);
        let t2 = s.interpolate(&sub[i], &sub[i + 1], 0.5);
        let target = s.interpolate(&t1, &t2, 0.5);
        if s.distance(&sub[i], &target) > 0.01
            && w.check_motion(&sub[i - 1], &target)
            && w.check_motion(&target, &sub[i + 1])
        {
            sub[i] = target;
        }
        i += 2;
    }
    *path = sub;
}

#[test]
fn the_bspline_step_checks_the_halves_that_subdivision_makes() {
    let mut rng = seeded_rng(11);
    let (mut ours_bad, mut unchecked_bad, mut moved) = (0, 0, 0);
    for _ in 0..200 {
        let walls = ThinWalls::new(&mut rng);
        let mut path = walk(&walls, &mut rng);
        let mut naive = path.clone();
        let before = path.clone();
        moved += usize::from(bspline_step_with(&walls, &mut path, 0.01, 0.5));
        unchecked_bspline_step(&walls, &mut naive);
        let bad = |p: &[P]| p.windows(2).any(|s| !walls.check_motion(&s[0], &s[1]));
        ours_bad += usize::from(bad(&path));
        unchecked_bad += usize::from(bad(&naive));
        // Segments whose ends stayed are kept whole: every vertex of the result is an
        // original vertex, a moved one or a segment midpoint.
        assert!(path.len() < 2 * before.len());
    }
    assert_eq!(ours_bad, 0, "paths with a motion the checker refuses");
    assert!(moved > 150, "vertices moved in {moved} of 200 paths");
    assert!(
        unchecked_bad > 0,
        "the unchecked step should fail somewhere, or this test proves nothing"
    );
}

#[test]
fn greedy_shortcut_and_the_vamp_pipeline_take_the_straight_line_when_it_is_free() {
    let mut rng = seeded_rng(3);
    let mut empty = ThinWalls::new(&mut rng);
    empty.walls.clear();
    let path = walk(&empty, &mut rng);
    let mut p = path.clone();
    assert!(shortcut_greedy_with(
        &empty,
        &mut p,
        &Termination::time(1.0)
    ));
    assert_eq!(p, vec![path[0], path[39]]);
    let mut p = path.clone();
    let report = Pipeline::vamp().run(&empty, &mut p, &mut Termination::time(1.0), &mut rng);
    assert!(report.straight && report.rounds == 0);
    assert_eq!(p, vec![path[0], path[39]]);
}
