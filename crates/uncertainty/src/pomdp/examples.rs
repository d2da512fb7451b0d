//! Small models built in code, for examples, tests and exercises.

use crate::pomdp::{Pomdp, PomdpBuilder};

/// The tiger problem (Kaelbling, Littman & Cassandra 1998) exactly as `tiger.95.POMDP`:
/// states `tiger-left`, `tiger-right`; actions `listen` (−1, hears the tiger's side
/// right 85% of the time), `open-left`, `open-right` (+10 for the tiger-free door, −100
/// for the tiger's; the problem then resets); γ = 0.95, uniform start.
pub fn tiger() -> Pomdp {
    let mut b = PomdpBuilder::new(
        &["tiger-left", "tiger-right"],
        &["listen", "open-left", "open-right"],
        &["tiger-left", "tiger-right"],
        0.95,
    );
    for s in 0..2 {
        b.transition(s, 0, s, 1.0);
        for a in 1..3 {
            b.transition(s, a, 0, 0.5).transition(s, a, 1, 0.5);
            b.observation(a, s, 0, 0.5).observation(a, s, 1, 0.5);
        }
        b.observation(0, s, s, 0.85).observation(0, s, 1 - s, 0.15);
        b.reward(s, 0, -1.0);
    }
    b.reward(0, 1, -100.0)
        .reward(1, 1, 10.0)
        .reward(0, 2, 10.0)
        .reward(1, 2, -100.0);
    b.initial(&[(0, 0.5), (1, 0.5)]);
    b.build().expect("the tiger model is valid")
}
