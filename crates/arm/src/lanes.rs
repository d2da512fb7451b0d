//! Forward kinematics and collision checking of 8 configurations at once, in f32 SIMD
//! lanes (VAMP's layout).
//!
//! A *block* is one [`f32x8`] per joint: lane `l` of row `j` is joint `j` of
//! configuration `l`. Frames are 3×3 rotations and translations with one `f32x8` per
//! entry; spheres are tested as x, y, z rows against obstacles whose parameters were
//! broadcast into lanes once ([`LaneEnvironment`]).
//!
//! Only the frames of moving joints are computed: every sphere of a link hung on fixed
//! joints is re-expressed, when the robot is compiled, in the frame of its nearest
//! moving ancestor. Checks run from the far end of the tree inwards, each link's bounding
//! sphere first; [`LaneRobot::collides_any`] returns as soon as any lane collides.
//!
//! # Performance
//! `wide` picks its instructions when the crate is compiled: with AVX (`-C
//! target-feature=+avx2,+fma` or `-C target-cpu=native`) an `f32x8` is one register;
//! without, two SSE2 halves on x86_64 and two NEON halves on aarch64. The results are
//! the same either way up to fused multiply-add rounding.

use crate::collision::{Environment, Obstacle};
use crate::model::{ArmModel, Motion, Transform};
use std::cell::RefCell;
use std::ops::Range;
use wide::f32x8;

/// The number of configurations per block.
pub const LANES: usize = 8;

/// Coefficients below this are treated as exact zeros when multiplying by a constant
/// rotation (URDF's `1.5707963` leaves cosines of 1e-17 that f32 cannot see anyway).
const ZERO_COEFFICIENT: f64 = 1e-9;

#[derive(Clone, Copy)]
struct Frame {
    /// Row-major rotation: `r[3 * i + j]`.
    r: [f32x8; 9],
    t: [f32x8; 3],
}

#[derive(Clone, Copy, Debug)]
enum LaneMotion {
    /// About ±(coordinate axis `axis`).
    AxisRevolute { axis: usize, sign: f32 },
    /// About a general unit axis.
    Revolute { k: [f32; 3] },
    /// Along a unit axis.
    Prismatic { k: [f32; 3] },
}

#[derive(Clone, Debug)]
struct LaneJoint {
    parent: usize,
    /// `None` where the rotation is the identity.
    origin_r: Option<[f32; 9]>,
    origin_t: [f32; 3],
    motion: LaneMotion,
    index: usize,
    multiplier: f32,
    offset: f32,
}

#[derive(Clone, Debug)]
struct LaneLink {
    frame: usize,
    spheres: Range<usize>,
    bound: [f32; 4],
}

/// A robot compiled for lane-wise kinematics and collision checks.
#[derive(Clone, Debug)]
pub struct LaneRobot {
    dof: usize,
    joints: Vec<LaneJoint>,
    /// Sphere centres in their frame, and radii, in the model's sphere order.
    spheres: Vec<[f32; 4]>,
    links: Vec<LaneLink>,
    check_order: Vec<usize>,
    self_pairs: Vec<(usize, usize)>,
}

fn rows(m: &glam::DMat3) -> [f32; 9] {
    let c = m.to_cols_array_2d();
    std::array::from_fn(|k| c[k % 3][k / 3] as f32)
}

impl LaneRobot {
    /// Compiles the model.
    pub fn new(model: &ArmModel) -> LaneRobot {
        let offsets = model.rigid_offsets();
        let mut frame_of_link = vec![usize::MAX; model.links().len()];
        let mut joints = Vec::new();
        for (i, link) in model.links().iter().enumerate() {
            let (axis, variable, revolute) = match link.motion {
                Motion::Fixed => {
                    if link.parent.is_none() {
                        frame_of_link[i] = 0;
                    }
                    continue;
                }
                Motion::Revolute { axis, variable } => (axis, variable, true),
                Motion::Prismatic { axis, variable } => (axis, variable, false),
            };
            let parent = link.parent.expect("only the root has no parent");
            let (pf_link, to_parent) = offsets[parent];
            let origin = to_parent.compose(&link.origin);
            let k = [axis.x as f32, axis.y as f32, axis.z as f32];
            let motion = if !revolute {
                LaneMotion::Prismatic { k }
            } else if let Some(a) = (0..3).find(|&a| (axis[a].abs() - 1.0).abs() < 1e-12) {
                LaneMotion::AxisRevolute {
                    axis: a,
                    sign: axis[a].signum() as f32,
                }
            } else {
                LaneMotion::Revolute { k }
            };
            let identity = (origin.rotation - glam::DMat3::IDENTITY)
                .to_cols_array()
                .iter()
                .all(|v| v.abs() < ZERO_COEFFICIENT);
            joints.push(LaneJoint {
                parent: frame_of_link[pf_link],
                origin_r: (!identity).then(|| rows(&origin.rotation)),
                origin_t: origin.translation.as_vec3().to_array(),
                motion,
                index: variable.index,
                multiplier: variable.multiplier as f32,
                offset: variable.offset as f32,
            });
            frame_of_link[i] = joints.len();
        }
        let mut spheres = Vec::with_capacity(model.spheres().len());
        let mut links = Vec::new();
        for sl in model.sphere_links() {
            let (f_link, to_frame): (usize, Transform) = offsets[sl.link];
            for &(c, r) in &model.spheres()[sl.spheres.clone()] {
                let w = to_frame.apply(c).as_vec3();
                spheres.push([w.x, w.y, w.z, r as f32]);
            }
            let b = to_frame.apply(sl.bound_center).as_vec3();
            links.push(LaneLink {
                frame: frame_of_link[f_link],
                spheres: sl.spheres.clone(),
                // A little slack so that f32 rounding can never let a bounding sphere
                // miss while one of its spheres hits.
                bound: [b.x, b.y, b.z, sl.bound_radius as f32 + 1e-5],
            });
        }
        LaneRobot {
            dof: model.dof(),
            joints,
            spheres,
            links,
            check_order: model.check_order().to_vec(),
            self_pairs: model.self_pairs().to_vec(),
        }
    }

    /// The number of rows a block must have (the robot's coordinates).
    pub fn dof(&self) -> usize {
        self.dof
    }

    fn frames(&self, block: &[f32x8], frames: &mut Vec<Frame>) {
        assert_eq!(block.len(), self.dof, "a block has one row per joint");
        let one = f32x8::ONE;
        let zero = f32x8::ZERO;
        frames.clear();
        frames.push(Frame {
            r: [one, zero, zero, zero, one, zero, zero, zero, one],
            t: [zero; 3],
        });
        for j in &self.joints {
            let p = frames[j.parent];
            // The joint frame before its motion: parent · origin.
            let mut r = p.r;
            if let Some(o) = &j.origin_r {
                for i in 0..3 {
                    for c in 0..3 {
                        let mut acc = zero;
                        for k in 0..3 {
                            let coef = o[3 * k + c];
                            if (coef as f64).abs() > ZERO_COEFFICIENT {
                                acc = p.r[3 * i + k].mul_add(f32x8::splat(coef), acc);
                            }
                        }
                        r[3 * i + c] = acc;
                    }
                }
            }
            let mut t = p.t;
            for (i, ti) in t.iter_mut().enumerate() {
                for k in 0..3 {
                    let coef = j.origin_t[k];
                    if coef != 0.0 {
                        *ti = p.r[3 * i + k].mul_add(f32x8::splat(coef), *ti);
                    }
                }
            }
            let q = block[j.index].mul_add(f32x8::splat(j.multiplier), f32x8::splat(j.offset));
            match j.motion {
                LaneMotion::AxisRevolute { axis, sign } => {
                    let (s, c) = q.sin_cos();
                    let s = s * f32x8::splat(sign);
                    let (b, d) = ((axis + 1) % 3, (axis + 2) % 3);
                    for i in 0..3 {
                        let (rb, rd) = (r[3 * i + b], r[3 * i + d]);
                        r[3 * i + b] = rb.mul_add(c, rd * s);
                        r[3 * i + d] = rd.mul_add(c, -(rb * s));
                    }
                }
                LaneMotion::Revolute { k } => {
                    let (s, c) = q.sin_cos();
                    let v = one - c;
                    let kk = k.map(f32x8::splat);
                    // Rodrigues: M = c·I + s·[k]ₓ + (1 − c)·k kᵀ.
                    let m = |a: usize, b: usize| {
                        let outer = v * kk[a] * kk[b];
                        let cross = match (a, b) {
                            (0, 1) => -kk[2],
                            (1, 0) => kk[2],
                            (0, 2) => kk[1],
                            (2, 0) => -kk[1],
                            (1, 2) => -kk[0],
                            (2, 1) => kk[0],
                            _ => zero,
                        };
                        let diag = if a == b { c } else { zero };
                        diag + s * cross + outer
                    };
                    let mm: [f32x8; 9] = std::array::from_fn(|e| m(e / 3, e % 3));
                    let old = r;
                    for i in 0..3 {
                        for c2 in 0..3 {
                            r[3 * i + c2] = old[3 * i] * mm[c2]
                                + old[3 * i + 1] * mm[3 + c2]
                                + old[3 * i + 2] * mm[6 + c2];
                        }
                    }
                }
                LaneMotion::Prismatic { k } => {
                    for (i, ti) in t.iter_mut().enumerate() {
                        let dir = r[3 * i] * f32x8::splat(k[0])
                            + r[3 * i + 1] * f32x8::splat(k[1])
                            + r[3 * i + 2] * f32x8::splat(k[2]);
                        *ti = dir.mul_add(q, *ti);
                    }
                }
            }
            frames.push(Frame { r, t });
        }
    }

    #[inline]
    fn place(frame: &Frame, local: &[f32; 4]) -> [f32x8; 3] {
        std::array::from_fn(|i| {
            frame.r[3 * i].mul_add(
                f32x8::splat(local[0]),
                frame.r[3 * i + 1].mul_add(
                    f32x8::splat(local[1]),
                    frame.r[3 * i + 2].mul_add(f32x8::splat(local[2]), frame.t[i]),
                ),
            )
        })
    }

    /// Every sphere's world centre per lane, `[x, y, z]` rows, in the model's sphere
    /// order (the vectorised counterpart of [`ArmModel::sphere_centers`]).
    ///
    /// # Panics
    /// When the block does not have one row per joint.
    pub fn sphere_centers(&self, block: &[f32x8]) -> Vec<[f32x8; 3]> {
        let mut frames = Vec::new();
        self.frames(block, &mut frames);
        let mut out = vec![[f32x8::ZERO; 3]; self.spheres.len()];
        for l in &self.links {
            for s in l.spheres.clone() {
                out[s] = Self::place(&frames[l.frame], &self.spheres[s]);
            }
        }
        out
    }

    /// Whether any lane's configuration collides (with the scene or itself). Stops at
    /// the first collision found. Joint limits are not checked.
    ///
    /// # Panics
    /// When the block does not have one row per joint.
    pub fn collides_any(&self, env: &LaneEnvironment, block: &[f32x8]) -> bool {
        SCRATCH
            .with(|s| self.check::<true>(env, block, &mut s.borrow_mut()))
            .any()
    }

    /// Which lanes collide, checked completely per lane. Joint limits are not checked.
    ///
    /// # Panics
    /// When the block does not have one row per joint.
    pub fn collision_mask(&self, env: &LaneEnvironment, block: &[f32x8]) -> [bool; LANES] {
        let m = SCRATCH
            .with(|s| self.check::<false>(env, block, &mut s.borrow_mut()))
            .to_bitmask();
        std::array::from_fn(|l| m & (1 << l) != 0)
    }

    fn check<const ANY: bool>(
        &self,
        env: &LaneEnvironment,
        block: &[f32x8],
        s: &mut Scratch,
    ) -> f32x8 {
        self.frames(block, &mut s.frames);
        s.placed.clear();
        s.placed.resize(self.links.len(), false);
        s.world.resize(self.spheres.len(), [f32x8::ZERO; 3]);
        s.bounds.clear();
        for l in &self.links {
            s.bounds.push(Self::place(&s.frames[l.frame], &l.bound));
        }
        let mut hit = f32x8::ZERO;
        macro_rules! done {
            () => {
                if (ANY && hit.any()) || (!ANY && hit.all()) {
                    return hit;
                }
            };
        }
        for &li in &self.check_order {
            let link = &self.links[li];
            let [bx, by, bz] = s.bounds[li];
            let br = f32x8::splat(link.bound[3]);
            // How far from the base origin any lane's link can reach.
            let reach = dist2(&[bx, by, bz], &[f32x8::ZERO; 3])
                .sqrt()
                .to_array()
                .into_iter()
                .fold(0.0f32, f32::max)
                + link.bound[3];
            macro_rules! kind {
                ($items:expr) => {
                    hit |= self.link_env::<_, ANY>(
                        $items.as_slice(),
                        li,
                        [bx, by, bz],
                        br,
                        reach,
                        s,
                        !hit,
                    );
                    done!();
                };
            }
            // Boxes first: the tables, shelves and walls the arm meets most.
            kind!(env.z_cuboids);
            kind!(env.cuboids);
            kind!(env.z_capsules);
            kind!(env.capsules);
            kind!(env.spheres);
            kind!(env.cylinders);
        }
        for &(a, b) in &self.self_pairs {
            let (la, lb) = (&self.links[a], &self.links[b]);
            let rr = f32x8::splat(la.bound[3] + lb.bound[3]);
            let near = dist2(&s.bounds[a], &s.bounds[b]).simd_lt(rr * rr) & !hit;
            if !near.any() {
                continue;
            }
            self.ensure_placed(a, s);
            self.ensure_placed(b, s);
            let rb = f32x8::splat(lb.bound[3]);
            for i in la.spheres.clone() {
                // Sphere i against b's bounding sphere before b's spheres.
                let ri = f32x8::splat(self.spheres[i][3]);
                let reach = ri + rb;
                if !(dist2(&s.world[i], &s.bounds[b]).simd_lt(reach * reach) & near).any() {
                    continue;
                }
                for k in lb.spheres.clone() {
                    let rr = f32x8::splat(self.spheres[i][3] + self.spheres[k][3]);
                    hit |= dist2(&s.world[i], &s.world[k]).simd_lt(rr * rr);
                }
                done!();
            }
        }
        hit
    }

    fn ensure_placed(&self, li: usize, s: &mut Scratch) {
        if !s.placed[li] {
            let l = &self.links[li];
            for k in l.spheres.clone() {
                s.world[k] = Self::place(&s.frames[l.frame], &self.spheres[k]);
            }
            s.placed[li] = true;
        }
    }

    /// The lanes (among `open`) where a sphere of link `li` hits an obstacle of `items`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn link_env<T: LaneShape, const ANY: bool>(
        &self,
        items: &[Near<T>],
        li: usize,
        bound: [f32x8; 3],
        bound_r: f32x8,
        reach: f32,
        s: &mut Scratch,
        open: f32x8,
    ) -> f32x8 {
        let mut hit = f32x8::ZERO;
        for item in items {
            if item.near >= reach {
                break;
            }
            let o = &item.shape;
            if !(o.hits(&bound, bound_r) & open).any() {
                continue;
            }
            self.ensure_placed(li, s);
            for k in self.links[li].spheres.clone() {
                hit |= o.hits(&s.world[k], f32x8::splat(self.spheres[k][3]));
            }
            // Any mode stops at the first hit; mask mode goes on while some lane that
            // was open is still free.
            if (ANY && (hit & open).any()) || (!ANY && !(open & !hit).any()) {
                return hit;
            }
        }
        hit
    }
}

#[inline]
fn dist2(a: &[f32x8; 3], b: &[f32x8; 3]) -> f32x8 {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx.mul_add(dx, dy.mul_add(dy, dz * dz))
}

#[derive(Default)]
struct Scratch {
    frames: Vec<Frame>,
    world: Vec<[f32x8; 3]>,
    placed: Vec<bool>,
    bounds: Vec<[f32x8; 3]>,
}

thread_local! {
    // Reused between calls so that a check allocates nothing.
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

trait LaneShape {
    /// The lanes where the sphere (centre `c`, radius `r`) overlaps the shape.
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8;
}

#[derive(Clone, Copy, Debug)]
struct LaneSphere {
    c: [f32x8; 3],
    r: f32x8,
}

impl LaneShape for LaneSphere {
    #[inline]
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8 {
        let s = r + self.r;
        dist2(c, &self.c).simd_lt(s * s)
    }
}

#[derive(Clone, Copy, Debug)]
struct LaneCuboid {
    c: [f32x8; 3],
    /// The box axes (columns of its rotation): `axes[3 * i + k]` = axis i, coordinate k.
    axes: [f32x8; 9],
    h: [f32x8; 3],
}

impl LaneShape for LaneCuboid {
    #[inline]
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8 {
        let d = [c[0] - self.c[0], c[1] - self.c[1], c[2] - self.c[2]];
        let mut acc = f32x8::ZERO;
        for i in 0..3 {
            let u = self.axes[3 * i].mul_add(
                d[0],
                self.axes[3 * i + 1].mul_add(d[1], self.axes[3 * i + 2] * d[2]),
            );
            let e = (u.abs() - self.h[i]).max(f32x8::ZERO);
            acc = e.mul_add(e, acc);
        }
        acc.simd_lt(r * r)
    }
}

/// A box rotated about z only (almost every MBM box): its local z is the world's, so
/// two of the nine rotation terms are needed.
#[derive(Clone, Copy, Debug)]
struct LaneZCuboid {
    c: [f32x8; 3],
    /// The box's local x axis (cos, sin) in the world xy plane.
    cos: f32x8,
    sin: f32x8,
    h: [f32x8; 3],
}

impl LaneShape for LaneZCuboid {
    #[inline]
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8 {
        let (dx, dy, dz) = (c[0] - self.c[0], c[1] - self.c[1], c[2] - self.c[2]);
        let u = [
            self.cos.mul_add(dx, self.sin * dy),
            self.cos.mul_add(dy, -(self.sin * dx)),
            dz,
        ];
        let mut acc = f32x8::ZERO;
        for (ui, hi) in u.iter().zip(&self.h) {
            let e = (ui.abs() - *hi).max(f32x8::ZERO);
            acc = e.mul_add(e, acc);
        }
        acc.simd_lt(r * r)
    }
}

/// A capsule with a vertical axis (MBM's cans and posts).
#[derive(Clone, Copy, Debug)]
struct LaneZCapsule {
    x: f32x8,
    y: f32x8,
    z_low: f32x8,
    z_high: f32x8,
    r: f32x8,
}

impl LaneShape for LaneZCapsule {
    #[inline]
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8 {
        let dx = c[0] - self.x;
        let dy = c[1] - self.y;
        let dz = c[2] - c[2].max(self.z_low).min(self.z_high);
        let s = r + self.r;
        dx.mul_add(dx, dy.mul_add(dy, dz * dz)).simd_lt(s * s)
    }
}

#[derive(Clone, Copy, Debug)]
struct LaneCapsule {
    a: [f32x8; 3],
    ab: [f32x8; 3],
    inv_len2: f32x8,
    r: f32x8,
}

impl LaneShape for LaneCapsule {
    #[inline]
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8 {
        let d = [c[0] - self.a[0], c[1] - self.a[1], c[2] - self.a[2]];
        let proj = d[0].mul_add(self.ab[0], d[1].mul_add(self.ab[1], d[2] * self.ab[2]));
        let t = (proj * self.inv_len2).max(f32x8::ZERO).min(f32x8::ONE);
        let e = [
            self.ab[0].mul_add(-t, d[0]),
            self.ab[1].mul_add(-t, d[1]),
            self.ab[2].mul_add(-t, d[2]),
        ];
        let s = r + self.r;
        e[0].mul_add(e[0], e[1].mul_add(e[1], e[2] * e[2]))
            .simd_lt(s * s)
    }
}

#[derive(Clone, Copy, Debug)]
struct LaneCylinder {
    c: [f32x8; 3],
    axes: [f32x8; 9],
    r: f32x8,
    hl: f32x8,
}

impl LaneShape for LaneCylinder {
    #[inline]
    fn hits(&self, c: &[f32x8; 3], r: f32x8) -> f32x8 {
        let d = [c[0] - self.c[0], c[1] - self.c[1], c[2] - self.c[2]];
        let u: [f32x8; 3] = std::array::from_fn(|i| {
            self.axes[3 * i].mul_add(
                d[0],
                self.axes[3 * i + 1].mul_add(d[1], self.axes[3 * i + 2] * d[2]),
            )
        });
        let radial = u[0].mul_add(u[0], u[1] * u[1]).sqrt();
        let dr = (radial - self.r).max(f32x8::ZERO);
        let dz = (u[2].abs() - self.hl).max(f32x8::ZERO);
        dr.mul_add(dr, dz * dz).simd_lt(r * r)
    }
}

/// A scene's obstacles broadcast into lanes, grouped by kind.
#[derive(Clone, Debug, Default)]
pub struct LaneEnvironment {
    spheres: Vec<Near<LaneSphere>>,
    cuboids: Vec<Near<LaneCuboid>>,
    z_cuboids: Vec<Near<LaneZCuboid>>,
    capsules: Vec<Near<LaneCapsule>>,
    z_capsules: Vec<Near<LaneZCapsule>>,
    cylinders: Vec<Near<LaneCylinder>>,
}

/// A shape with its distance from the robot's base origin: the obstacles of each kind
/// are sorted by it, so the scan for a link stops at the first obstacle farther away
/// than the link can be (VAMP sorts its obstacles the same way).
#[derive(Clone, Copy, Debug)]
struct Near<T> {
    near: f32,
    shape: T,
}

fn splat3(v: glam::DVec3) -> [f32x8; 3] {
    [v.x, v.y, v.z].map(|x| f32x8::splat(x as f32))
}

fn axes(m: &glam::DMat3) -> [f32x8; 9] {
    let c = m.to_cols_array();
    c.map(|x| f32x8::splat(x as f32))
}

impl LaneEnvironment {
    /// Broadcasts the scene, each kind of obstacle sorted by its distance from the
    /// base origin.
    pub fn new(env: &Environment) -> LaneEnvironment {
        let mut out = LaneEnvironment::default();
        for o in &env.obstacles {
            // Slack for f32 rounding: the cut may only ever keep too many obstacles.
            let near = (o.separation(glam::DVec3::ZERO, 0.0) - 1e-4).max(0.0) as f32;
            macro_rules! near {
                ($shape:expr) => {
                    Near {
                        near,
                        shape: $shape,
                    }
                };
            }
            match *o {
                Obstacle::Sphere { center, radius } => out.spheres.push(near!(LaneSphere {
                    c: splat3(center),
                    r: f32x8::splat(radius as f32),
                })),
                Obstacle::Cuboid {
                    center,
                    rotation,
                    half_extents,
                } if rotation.z_axis == glam::DVec3::Z => out.z_cuboids.push(near!(LaneZCuboid {
                    c: splat3(center),
                    cos: f32x8::splat(rotation.x_axis.x as f32),
                    sin: f32x8::splat(rotation.x_axis.y as f32),
                    h: splat3(half_extents),
                })),
                Obstacle::Capsule { a, b, radius } if a.x == b.x && a.y == b.y => {
                    out.z_capsules.push(near!(LaneZCapsule {
                        x: f32x8::splat(a.x as f32),
                        y: f32x8::splat(a.y as f32),
                        z_low: f32x8::splat(a.z.min(b.z) as f32),
                        z_high: f32x8::splat(a.z.max(b.z) as f32),
                        r: f32x8::splat(radius as f32),
                    }))
                }
                Obstacle::Cuboid {
                    center,
                    rotation,
                    half_extents,
                } => out.cuboids.push(near!(LaneCuboid {
                    c: splat3(center),
                    axes: axes(&rotation),
                    h: splat3(half_extents),
                })),
                Obstacle::Capsule { a, b, radius } => {
                    let ab = b - a;
                    let len2 = ab.length_squared();
                    out.capsules.push(near!(LaneCapsule {
                        a: splat3(a),
                        ab: splat3(ab),
                        inv_len2: f32x8::splat(if len2 > 0.0 { (1.0 / len2) as f32 } else { 0.0 }),
                        r: f32x8::splat(radius as f32),
                    }))
                }
                Obstacle::Cylinder {
                    center,
                    rotation,
                    radius,
                    half_length,
                } => out.cylinders.push(near!(LaneCylinder {
                    c: splat3(center),
                    axes: axes(&rotation),
                    r: f32x8::splat(radius as f32),
                    hl: f32x8::splat(half_length as f32),
                })),
            }
        }
        out.spheres.sort_by(|a, b| a.near.total_cmp(&b.near));
        out.cuboids.sort_by(|a, b| a.near.total_cmp(&b.near));
        out.capsules.sort_by(|a, b| a.near.total_cmp(&b.near));
        out.z_cuboids.sort_by(|a, b| a.near.total_cmp(&b.near));
        out.z_capsules.sort_by(|a, b| a.near.total_cmp(&b.near));
        out.cylinders.sort_by(|a, b| a.near.total_cmp(&b.near));
        out
    }
}

/// Packs up to 8 configurations into a block (missing lanes repeat the last one).
///
/// # Panics
/// When `configs` is empty or longer than [`LANES`].
pub fn block_of<const N: usize>(configs: &[[f64; N]]) -> [f32x8; N] {
    assert!(!configs.is_empty() && configs.len() <= LANES);
    std::array::from_fn(|j| {
        f32x8::new(std::array::from_fn(|l| {
            configs[l.min(configs.len() - 1)][j] as f32
        }))
    })
}
