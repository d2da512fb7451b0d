//! Axis-aligned bounding boxes.

use crate::{Real, Vec2, Vec3};

/// An axis-aligned box in the plane, `min ≤ max` componentwise when non-empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb2 {
    /// The lower corner.
    pub min: Vec2,
    /// The upper corner.
    pub max: Vec2,
}

/// An axis-aligned box in space, `min ≤ max` componentwise when non-empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb3 {
    /// The lower corner.
    pub min: Vec3,
    /// The upper corner.
    pub max: Vec3,
}

macro_rules! impl_aabb {
    ($Aabb:ident, $Vec:ident) => {
        impl $Aabb {
            /// The box with these corners.
            #[inline]
            pub fn new(min: $Vec, max: $Vec) -> Self {
                Self { min, max }
            }

            /// The empty box (the identity of [`Self::merged`]).
            pub const EMPTY: Self = Self {
                min: $Vec::splat(Real::INFINITY),
                max: $Vec::splat(Real::NEG_INFINITY),
            };

            /// The smallest box holding every point (empty for no points).
            pub fn from_points(points: impl IntoIterator<Item = $Vec>) -> Self {
                points.into_iter().fold(Self::EMPTY, |b, p| b.including(p))
            }

            /// Whether the box holds no point.
            #[inline]
            pub fn is_empty(&self) -> bool {
                self.min.cmpgt(self.max).any()
            }

            /// This box grown to include `p`.
            #[inline]
            pub fn including(&self, p: $Vec) -> Self {
                Self {
                    min: self.min.min(p),
                    max: self.max.max(p),
                }
            }

            /// The smallest box holding both.
            #[inline]
            pub fn merged(&self, other: &Self) -> Self {
                Self {
                    min: self.min.min(other.min),
                    max: self.max.max(other.max),
                }
            }

            /// Whether the closed boxes share a point.
            #[inline]
            pub fn intersects(&self, other: &Self) -> bool {
                self.min.cmple(other.max).all() && other.min.cmple(self.max).all()
            }

            /// Whether the closed box holds `p`.
            #[inline]
            pub fn contains(&self, p: $Vec) -> bool {
                self.min.cmple(p).all() && p.cmple(self.max).all()
            }

            /// The side lengths.
            #[inline]
            pub fn extents(&self) -> $Vec {
                self.max - self.min
            }

            /// The centre.
            #[inline]
            pub fn center(&self) -> $Vec {
                (self.min + self.max) * 0.5
            }

            /// The box grown by `margin` on every side.
            #[inline]
            pub fn loosened(&self, margin: Real) -> Self {
                Self {
                    min: self.min - $Vec::splat(margin),
                    max: self.max + $Vec::splat(margin),
                }
            }

            /// The area (2D) or volume (3D); 0 for an empty box.
            #[inline]
            pub fn measure(&self) -> Real {
                if self.is_empty() {
                    0.0
                } else {
                    self.extents().element_product()
                }
            }

            /// The distance from `p` to the box (0 inside).
            #[inline]
            pub fn distance_to_point(&self, p: $Vec) -> Real {
                let d = (self.min - p).max(p - self.max).max($Vec::ZERO);
                d.length()
            }
        }
    };
}

impl_aabb!(Aabb2, Vec2);
impl_aabb!(Aabb3, Vec3);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes() {
        let a = Aabb2::from_points([Vec2::new(0.0, 1.0), Vec2::new(2.0, -1.0)]);
        assert_eq!(a, Aabb2::new(Vec2::new(0.0, -1.0), Vec2::new(2.0, 1.0)));
        assert!(a.intersects(&Aabb2::new(Vec2::new(2.0, 1.0), Vec2::new(3.0, 3.0))));
        assert!(!a.intersects(&Aabb2::new(Vec2::new(2.1, 1.0), Vec2::new(3.0, 3.0))));
        assert!(Aabb3::EMPTY.is_empty());
        assert_eq!(a.measure(), 4.0);
        assert_eq!(a.distance_to_point(Vec2::new(5.0, 5.0)), 5.0);
    }
}
