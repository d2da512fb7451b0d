//! Helpers shared by the unit tests.

/// A fixed linear congruential stream (Knuth's MMIX constants), the high 31 bits of each
/// state: reproducible pseudo-random numbers without a dependency.
pub(crate) fn lcg(mut state: u64) -> impl FnMut() -> u64 {
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        state >> 33
    }
}
