//! The lane arithmetic behind [`crate::lanes`], in two instruction sets chosen at run time.
//!
//! [`Lane`] is the handful of 8-lane f32 operations the kinematics and the collision
//! tests use. It has two implementations:
//!
//! * [`f32x8`] from `wide`, whatever the build targets (two SSE2 halves on a default
//!   x86_64 build, two NEON halves on aarch64, one AVX register when the build enables
//!   AVX);
//! * on x86_64, `Avx`, one `__m256` register, used inside functions compiled with
//!   `#[target_feature(enable = "avx2,fma")]` when the CPU has AVX2 and FMA
//!   ([`SimdLevel::detect`]).
//!
//! Both compute every operation with the same IEEE rounding: a multiply-add is a
//! multiply then an add (two roundings, never a fused instruction), square roots are
//! exactly rounded, and sine and cosine come from [`sin_cos`], one polynomial written
//! with these operations only. So the two paths give bit-identical results, and a
//! seeded plan is the same on every CPU, with or without AVX2.

use std::ops::{Add, BitAnd, BitOr, BitOrAssign, Mul, Neg, Not, Sub};
use wide::f32x8;

/// Which instructions the lane checks run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SimdLevel {
    /// `wide`'s `f32x8` as the build compiled it (SSE2 halves on a default x86_64 build,
    /// NEON halves on aarch64).
    Portable,
    /// One 256-bit AVX register per 8 lanes (x86_64 CPUs with AVX2 and FMA).
    Avx2,
}

impl SimdLevel {
    /// The fastest level this CPU supports (checked once per call; cached by the
    /// standard library).
    pub fn detect() -> SimdLevel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return SimdLevel::Avx2;
            }
        }
        SimdLevel::Portable
    }

    /// Whether this CPU can run the level.
    pub fn supported(self) -> bool {
        match self {
            SimdLevel::Portable => true,
            SimdLevel::Avx2 => SimdLevel::detect() == SimdLevel::Avx2,
        }
    }

    /// The name used in reports: `portable` or `avx2`.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Portable => "portable",
            SimdLevel::Avx2 => "avx2",
        }
    }
}

/// Eight f32 lanes (or a lane mask: all bits set where true).
pub(crate) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + BitOrAssign
    + Not<Output = Self>
{
    fn splat(x: f32) -> Self;
    fn load(v: f32x8) -> Self;
    fn store(self) -> f32x8;
    /// `self · m + a`, rounded after the multiply and after the add.
    fn mul_add(self, m: Self, a: Self) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// Lane-wise maximum (x86 `maxps`: the second operand where either is NaN).
    fn max(self, o: Self) -> Self;
    /// Lane-wise minimum (x86 `minps`).
    fn min(self, o: Self) -> Self;
    fn simd_lt(self, o: Self) -> Self;
    fn simd_eq(self, o: Self) -> Self;
    /// `t` where the mask `self` is set, else `f`.
    fn select(self, t: Self, f: Self) -> Self;
    fn any(self) -> bool;
    fn all(self) -> bool;
    fn to_bitmask(self) -> u32;
}

impl Lane for f32x8 {
    #[inline(always)]
    fn splat(x: f32) -> Self {
        f32x8::splat(x)
    }
    #[inline(always)]
    fn load(v: f32x8) -> Self {
        v
    }
    #[inline(always)]
    fn store(self) -> f32x8 {
        self
    }
    #[inline(always)]
    fn mul_add(self, m: Self, a: Self) -> Self {
        self * m + a
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32x8::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f32x8::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f32x8::fast_max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f32x8::fast_min(self, o)
    }
    #[inline(always)]
    fn simd_lt(self, o: Self) -> Self {
        f32x8::simd_lt(self, o)
    }
    #[inline(always)]
    fn simd_eq(self, o: Self) -> Self {
        f32x8::simd_eq(self, o)
    }
    #[inline(always)]
    fn select(self, t: Self, f: Self) -> Self {
        f32x8::select(self, t, f)
    }
    #[inline(always)]
    fn any(self) -> bool {
        f32x8::any(self)
    }
    #[inline(always)]
    fn all(self) -> bool {
        f32x8::all(self)
    }
    #[inline(always)]
    fn to_bitmask(self) -> u32 {
        f32x8::to_bitmask(self)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx;

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx {
    //! Every method is `#[inline(always)]` and is only ever reached from inside a
    //! `#[target_feature(enable = "avx2,fma")]` function (the dispatch in
    //! [`crate::lanes`] checks the CPU first), where the intrinsics inline.
    use super::Lane;
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, BitOrAssign, Mul, Neg, Not, Sub};
    use wide::f32x8;

    /// Eight f32 lanes in one AVX register.
    #[derive(Clone, Copy)]
    #[repr(transparent)]
    pub(crate) struct Avx(__m256);

    // SAFETY (every `unsafe` block below): the intrinsics need AVX (and AVX2/FMA for
    // none of these); `Avx` values only exist inside the AVX2 dispatch, which runs only
    // after `SimdLevel::detect` found AVX2 and FMA.
    macro_rules! binop {
        ($tr:ident, $m:ident, $f:ident) => {
            impl $tr for Avx {
                type Output = Avx;
                #[inline(always)]
                fn $m(self, o: Avx) -> Avx {
                    Avx(unsafe { $f(self.0, o.0) })
                }
            }
        };
    }
    binop!(Add, add, _mm256_add_ps);
    binop!(Sub, sub, _mm256_sub_ps);
    binop!(Mul, mul, _mm256_mul_ps);
    binop!(BitAnd, bitand, _mm256_and_ps);
    binop!(BitOr, bitor, _mm256_or_ps);

    impl BitOrAssign for Avx {
        #[inline(always)]
        fn bitor_assign(&mut self, o: Avx) {
            *self = *self | o;
        }
    }

    impl Neg for Avx {
        type Output = Avx;
        #[inline(always)]
        fn neg(self) -> Avx {
            Avx(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
        }
    }

    impl Not for Avx {
        type Output = Avx;
        #[inline(always)]
        fn not(self) -> Avx {
            Avx(unsafe { _mm256_xor_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(-1))) })
        }
    }

    impl Lane for Avx {
        #[inline(always)]
        fn splat(x: f32) -> Self {
            Avx(unsafe { _mm256_set1_ps(x) })
        }
        #[inline(always)]
        fn load(v: f32x8) -> Self {
            // SAFETY: f32x8 is 32 bytes of 8 f32 lanes in order, as __m256 is.
            Avx(unsafe { std::mem::transmute::<f32x8, __m256>(v) })
        }
        #[inline(always)]
        fn store(self) -> f32x8 {
            // SAFETY: as in `load`.
            unsafe { std::mem::transmute::<__m256, f32x8>(self.0) }
        }
        #[inline(always)]
        fn mul_add(self, m: Self, a: Self) -> Self {
            self * m + a
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            Avx(unsafe { _mm256_sqrt_ps(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            Avx(unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0) })
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            Avx(unsafe { _mm256_max_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            Avx(unsafe { _mm256_min_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn simd_lt(self, o: Self) -> Self {
            Avx(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn simd_eq(self, o: Self) -> Self {
            Avx(unsafe { _mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn select(self, t: Self, f: Self) -> Self {
            Avx(unsafe { _mm256_blendv_ps(f.0, t.0, self.0) })
        }
        #[inline(always)]
        fn any(self) -> bool {
            unsafe { _mm256_movemask_ps(self.0) != 0 }
        }
        #[inline(always)]
        fn all(self) -> bool {
            unsafe { _mm256_movemask_ps(self.0) == 0xff }
        }
        #[inline(always)]
        fn to_bitmask(self) -> u32 {
            unsafe { _mm256_movemask_ps(self.0) as u32 }
        }
    }
}

/// Rounds to the nearest integer (ties to even) for |x| < 2²²: adding and subtracting
/// 1.5·2²³ leaves no fraction bits.
#[inline(always)]
fn round<V: Lane>(x: V) -> V {
    let magic = V::splat(12_582_912.0);
    (x + magic) - magic
}

/// Sine and cosine of every lane, to about 2 ulp for |x| up to a few thousand radians
/// (joint angles are within a few turns). Cody–Waite reduction by π/2 in three parts,
/// then the minimax polynomials of Cephes' `sinf`/`cosf` on [−π/4, π/4] (coefficients
/// from S. Moshier's Cephes library), the quadrant picked by masks.
#[inline(always)]
pub(crate) fn sin_cos<V: Lane>(x: V) -> (V, V) {
    let k = round(x * V::splat(std::f32::consts::FRAC_2_PI));
    // π/2 = P1 + P2 + P3, P1 and P2 with few enough bits that k·P1, k·P2 are exact.
    let r = k.mul_add(V::splat(-1.570_312_5), x);
    let r = k.mul_add(V::splat(-4.837_513e-4), r);
    let r = k.mul_add(V::splat(-7.549_79e-8), r);
    let z = r * r;
    let sin = V::splat(-1.951_529_6e-4)
        .mul_add(z, V::splat(8.332_161e-3))
        .mul_add(z, V::splat(-1.666_665_5e-1));
    let sin = (sin * z).mul_add(r, r);
    let cos = V::splat(2.443_315_7e-5)
        .mul_add(z, V::splat(-1.388_731_6e-3))
        .mul_add(z, V::splat(4.166_664_6e-2));
    let cos = (cos * z * z).mul_add(V::splat(1.0), V::splat(1.0) - V::splat(0.5) * z);
    // Quadrant n = k mod 4, from k − 4·floor(k/4) (all exact in f32).
    let q = k * V::splat(0.25);
    let fq = round(q);
    let fq = fq - (q.simd_lt(fq) & V::splat(1.0));
    let n = k - V::splat(4.0) * fq;
    let odd = n.simd_eq(V::splat(1.0)) | n.simd_eq(V::splat(3.0));
    let s0 = odd.select(cos, sin);
    let c0 = odd.select(sin, cos);
    let sin_neg = !n.simd_lt(V::splat(2.0));
    let cos_neg = n.simd_eq(V::splat(1.0)) | n.simd_eq(V::splat(2.0));
    (sin_neg.select(-s0, s0), cos_neg.select(-c0, c0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_matches_f64_within_3e_7() {
        let mut worst = 0.0f64;
        let mut x = -20.0f32;
        while x < 20.0 {
            let v = f32x8::new(std::array::from_fn(|l| x + l as f32 * 1e-3));
            let (s, c) = sin_cos(v);
            for (l, (s, c)) in s.to_array().iter().zip(c.to_array()).enumerate() {
                let xl = (x + l as f32 * 1e-3) as f64;
                worst = worst
                    .max((*s as f64 - xl.sin()).abs())
                    .max((c as f64 - xl.cos()).abs());
            }
            x += 0.0173;
        }
        assert!(worst < 3e-7, "worst error {worst:e}");
    }

    #[test]
    fn sin_cos_quadrants_are_exact_at_multiples_of_half_pi() {
        let v = f32x8::new(std::array::from_fn(|l| {
            (l as f64 * std::f64::consts::FRAC_PI_2 - 4.0 * std::f64::consts::FRAC_PI_2) as f32
        }));
        let (s, c) = sin_cos(v);
        let want_s = [0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, -1.0];
        let want_c = [1.0, 0.0, -1.0, 0.0, 1.0, 0.0, -1.0, 0.0];
        for l in 0..8 {
            assert!((s.to_array()[l] - want_s[l]).abs() < 1e-6, "sin lane {l}");
            assert!((c.to_array()[l] - want_c[l]).abs() < 1e-6, "cos lane {l}");
        }
    }
}
