//! Line segments: intersection and distance.

use crate::predicates::collinear_point_on_segment;
use crate::{Real, Turn, Vec2, Vec3, turn};

/// A closed line segment in the plane, from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment2 {
    /// First end point.
    pub a: Vec2,
    /// Second end point.
    pub b: Vec2,
}

/// How two closed segments meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentIntersection {
    /// They share no point.
    None,
    /// They share exactly one point (a crossing, or an end point touching).
    Point(Vec2),
    /// They are collinear and share a sub-segment of positive length.
    Overlap(Segment2),
}

impl Segment2 {
    /// The segment from `a` to `b`.
    #[inline]
    pub fn new(a: Vec2, b: Vec2) -> Self {
        Self { a, b }
    }

    /// Its length.
    #[inline]
    pub fn length(&self) -> Real {
        self.a.distance(self.b)
    }

    /// The point at parameter `t` (0 at `a`, 1 at `b`).
    #[inline]
    pub fn point_at(&self, t: Real) -> Vec2 {
        self.a + (self.b - self.a) * t
    }

    /// Whether the two closed segments share at least one point (touching counts).
    ///
    /// # Behavior
    /// Exact: decided by the signs of [`crate::orient2d`], with no tolerance.
    #[inline]
    pub fn intersects(&self, other: &Segment2) -> bool {
        let (p1, p2, q1, q2) = (self.a, self.b, other.a, other.b);
        let d1 = turn(q1, q2, p1);
        let d2 = turn(q1, q2, p2);
        let d3 = turn(p1, p2, q1);
        let d4 = turn(p1, p2, q2);
        let straddles = |x: Turn, y: Turn| {
            matches!(
                (x, y),
                (Turn::Left, Turn::Right) | (Turn::Right, Turn::Left)
            )
        };
        if straddles(d1, d2) && straddles(d3, d4) {
            return true;
        }
        (d1 == Turn::Collinear && collinear_point_on_segment(p1, q1, q2))
            || (d2 == Turn::Collinear && collinear_point_on_segment(p2, q1, q2))
            || (d3 == Turn::Collinear && collinear_point_on_segment(q1, p1, p2))
            || (d4 == Turn::Collinear && collinear_point_on_segment(q2, p1, p2))
    }

    /// Whether the segments cross at a single point interior to both (a proper crossing:
    /// no end point touches the other segment, and they are not collinear).
    #[inline]
    pub fn crosses_properly(&self, other: &Segment2) -> bool {
        let d1 = turn(other.a, other.b, self.a);
        let d2 = turn(other.a, other.b, self.b);
        let d3 = turn(self.a, self.b, other.a);
        let d4 = turn(self.a, self.b, other.b);
        let opposite = |x: Turn, y: Turn| {
            matches!(
                (x, y),
                (Turn::Left, Turn::Right) | (Turn::Right, Turn::Left)
            )
        };
        opposite(d1, d2) && opposite(d3, d4)
    }

    /// How the two segments meet: not at all, at one point, or along an overlap.
    ///
    /// # Behavior
    /// Whether they meet, and whether they overlap, is decided exactly; the returned
    /// point or overlap is computed in floating point.
    pub fn intersection(&self, other: &Segment2) -> SegmentIntersection {
        if !self.intersects(other) {
            return SegmentIntersection::None;
        }
        let collinear = turn(self.a, self.b, other.a) == Turn::Collinear
            && turn(self.a, self.b, other.b) == Turn::Collinear;
        if collinear {
            // Project on the dominant axis of self (or of other if self is a point).
            let (base, dir) = if self.a != self.b {
                (self.a, self.b - self.a)
            } else {
                (other.a, other.b - other.a)
            };
            let len2 = dir.length_squared();
            if len2 == 0.0 {
                return SegmentIntersection::Point(self.a);
            }
            let param = |p: Vec2| (p - base).dot(dir) / len2;
            let (s0, s1) = minmax(param(self.a), param(self.b));
            let (o0, o1) = minmax(param(other.a), param(other.b));
            let lo = s0.max(o0);
            let hi = s1.min(o1);
            let pick = |t: Real| -> Vec2 {
                // Return an original end point when possible, to avoid rounding.
                for p in [self.a, self.b, other.a, other.b] {
                    if param(p) == t {
                        return p;
                    }
                }
                base + dir * t
            };
            if lo == hi {
                SegmentIntersection::Point(pick(lo))
            } else {
                SegmentIntersection::Overlap(Segment2::new(pick(lo), pick(hi)))
            }
        } else {
            // Exactly one common point. Prefer an end point that lies on the other
            // segment (exact), else compute the crossing.
            for (p, s) in [
                (self.a, other),
                (self.b, other),
                (other.a, self),
                (other.b, self),
            ] {
                if turn(s.a, s.b, p) == Turn::Collinear && collinear_point_on_segment(p, s.a, s.b) {
                    return SegmentIntersection::Point(p);
                }
            }
            let r = self.b - self.a;
            let s = other.b - other.a;
            let denom = r.perp_dot(s);
            let t = (other.a - self.a).perp_dot(s) / denom;
            SegmentIntersection::Point(self.point_at(t.clamp(0.0, 1.0)))
        }
    }

    /// The point of the segment closest to `p`, and its parameter in `[0, 1]`.
    #[inline]
    pub fn closest_point(&self, p: Vec2) -> (Vec2, Real) {
        let d = self.b - self.a;
        let len2 = d.length_squared();
        if len2 == 0.0 {
            return (self.a, 0.0);
        }
        let t = ((p - self.a).dot(d) / len2).clamp(0.0, 1.0);
        (self.a + d * t, t)
    }

    /// The Euclidean distance from `p` to the segment.
    ///
    /// # Example
    /// ```
    /// use piano_geom::{Segment2, Vec2};
    /// let s = Segment2::new(Vec2::ZERO, Vec2::new(2.0, 0.0));
    /// assert_eq!(s.distance_to_point(Vec2::new(1.0, 3.0)), 3.0);
    /// assert_eq!(s.distance_to_point(Vec2::new(5.0, 4.0)), 5.0);
    /// ```
    #[inline]
    pub fn distance_to_point(&self, p: Vec2) -> Real {
        self.closest_point(p).0.distance(p)
    }

    /// The distance between two segments (0 when they intersect).
    pub fn distance_to_segment(&self, other: &Segment2) -> Real {
        if self.intersects(other) {
            return 0.0;
        }
        self.distance_to_point(other.a)
            .min(self.distance_to_point(other.b))
            .min(other.distance_to_point(self.a))
            .min(other.distance_to_point(self.b))
    }
}

#[inline]
fn minmax(a: Real, b: Real) -> (Real, Real) {
    if a <= b { (a, b) } else { (b, a) }
}

/// The Euclidean distance from `p` to the closed segment `a`–`b` in 3D.
#[inline]
pub fn point_segment_distance3(p: Vec3, a: Vec3, b: Vec3) -> Real {
    let d = b - a;
    let len2 = d.length_squared();
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(d) / len2).clamp(0.0, 1.0);
    p.distance(a + d * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn seg(ax: Real, ay: Real, bx: Real, by: Real) -> Segment2 {
        Segment2::new(Vec2::new(ax, ay), Vec2::new(bx, by))
    }

    #[test]
    fn crossing_touching_and_disjoint() {
        let s = seg(0.0, 0.0, 2.0, 2.0);
        assert_eq!(
            s.intersection(&seg(0.0, 2.0, 2.0, 0.0)),
            SegmentIntersection::Point(Vec2::new(1.0, 1.0))
        );
        // T-junction: an end point on the other segment.
        assert_eq!(
            s.intersection(&seg(1.0, 1.0, 3.0, 0.0)),
            SegmentIntersection::Point(Vec2::new(1.0, 1.0))
        );
        assert!(!s.crosses_properly(&seg(1.0, 1.0, 3.0, 0.0)));
        assert_eq!(
            s.intersection(&seg(3.0, 0.0, 4.0, 0.0)),
            SegmentIntersection::None
        );
        // Parallel, not collinear.
        assert!(!s.intersects(&seg(0.0, 1.0, 2.0, 3.0)));
    }

    #[test]
    fn collinear_overlap_and_end_touch() {
        let s = seg(0.0, 0.0, 4.0, 0.0);
        assert_eq!(
            s.intersection(&seg(2.0, 0.0, 6.0, 0.0)),
            SegmentIntersection::Overlap(seg(2.0, 0.0, 4.0, 0.0))
        );
        assert_eq!(
            s.intersection(&seg(4.0, 0.0, 6.0, 0.0)),
            SegmentIntersection::Point(Vec2::new(4.0, 0.0))
        );
        assert_eq!(
            s.intersection(&seg(5.0, 0.0, 6.0, 0.0)),
            SegmentIntersection::None
        );
    }

    #[test]
    fn distance_3d() {
        let d = point_segment_distance3(Vec3::new(0.0, 1.0, 1.0), Vec3::ZERO, Vec3::X);
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
    }

    proptest! {
        // The intersection test agrees with a dense-sampling distance check when the
        // segments are clearly apart or clearly crossing.
        #[test]
        fn intersects_iff_distance_zero(
            ax in -5f64..5.0, ay in -5f64..5.0, bx in -5f64..5.0, by in -5f64..5.0,
            cx in -5f64..5.0, cy in -5f64..5.0, dx in -5f64..5.0, dy in -5f64..5.0,
        ) {
            let s = seg(ax, ay, bx, by);
            let t = seg(cx, cy, dx, dy);
            prop_assert_eq!(s.intersects(&t), t.intersects(&s));
            // Sampled distance is an upper bound of the true one.
            let mut sampled = Real::INFINITY;
            for i in 0..=200 {
                let p = s.point_at(i as Real / 200.0);
                sampled = sampled.min(t.distance_to_point(p));
            }
            if sampled > 1e-6 {
                // If they intersect, some sample lies within half a step of the crossing.
                if s.intersects(&t) {
                    prop_assert!(sampled <= s.length() / 200.0 + 1e-9);
                }
            } else {
                prop_assert!(s.intersects(&t) || s.distance_to_segment(&t) < 1e-5);
            }
            if let SegmentIntersection::Point(p) = s.intersection(&t) {
                prop_assert!(s.distance_to_point(p) < 1e-9 && t.distance_to_point(p) < 1e-9);
            }
        }
    }
}
