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
//! # Performance and run-time dispatch
//! A [`LaneRobot`] picks its instructions once, when it is compiled
//! ([`SimdLevel::detect`]): on an x86_64 CPU with AVX2 and FMA every check runs in a
//! function compiled for them, 8 lanes in one register, whatever flags the build used;
//! elsewhere `wide`'s `f32x8` as the build compiled it (two SSE2 halves on a default
//! x86_64 build, two NEON halves on aarch64). Both paths round every operation the same
//! way (no fused multiply-adds, one sine polynomial), so their results are
//! bit-identical: a seeded plan is the same on every CPU.

use crate::collision::{Environment, Obstacle};
use crate::error::ArmError;
use crate::model::{ArmModel, Motion, Transform};
#[cfg(target_arch = "x86_64")]
use crate::simd::Avx;
use crate::simd::SimdLevel;
use crate::simd::{Lane, sin_cos};
use std::cell::RefCell;
use std::ops::Range;
use wide::f32x8;

/// The number of configurations per block.
pub const LANES: usize = 8;

/// Coefficients below this are treated as exact zeros when multiplying by a constant
/// rotation (URDF's `1.5707963` leaves cosines of 1e-17 that f32 cannot see anyway).
const ZERO_COEFFICIENT: f64 = 1e-9;

#[derive(Clone, Copy)]
struct Frame<V> {
    /// Row-major rotation: `r[3 * i + j]`.
    r: [V; 9],
    t: [V; 3],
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
    simd: SimdLevel,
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
            simd: SimdLevel::detect(),
        }
    }

    /// The instructions the checks run on (the fastest the CPU has, unless
    /// [`set_simd`](Self::set_simd) chose another).
    pub fn simd(&self) -> SimdLevel {
        self.simd
    }

    /// Runs the checks on `level` from now on; [`ArmError::Unsupported`] when this CPU
    /// lacks it. The results do not change, only the speed.
    pub fn set_simd(&mut self, level: SimdLevel) -> Result<(), ArmError> {
        if !level.supported() {
            return Err(ArmError::Unsupported {
                what: format!("SIMD level `{}`", level.name()),
            });
        }
        self.simd = level;
        Ok(())
    }

    /// The number of rows a block must have (the robot's coordinates).
    pub fn dof(&self) -> usize {
        self.dof
    }

    #[inline(always)]
    fn frames<V: Lane>(&self, block: &[f32x8], frames: &mut Vec<Frame<V>>) {
        let one = V::splat(1.0);
        let zero = V::splat(0.0);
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
                                acc = p.r[3 * i + k].mul_add(V::splat(coef), acc);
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
                        *ti = p.r[3 * i + k].mul_add(V::splat(coef), *ti);
                    }
                }
            }
            let q = V::load(block[j.index]).mul_add(V::splat(j.multiplier), V::splat(j.offset));
            match j.motion {
                LaneMotion::AxisRevolute { axis, sign } => {
                    let (s, c) = sin_cos(q);
                    let s = s * V::splat(sign);
                    let (b, d) = ((axis + 1) % 3, (axis + 2) % 3);
                    for i in 0..3 {
                        let (rb, rd) = (r[3 * i + b], r[3 * i + d]);
                        r[3 * i + b] = rb.mul_add(c, rd * s);
                        r[3 * i + d] = rd.mul_add(c, -(rb * s));
                    }
                }
                LaneMotion::Revolute { k } => {
                    let (s, c) = sin_cos(q);
                    let v = one - c;
                    let kk = [V::splat(k[0]), V::splat(k[1]), V::splat(k[2])];
                    // Rodrigues: M = c·I + s·[k]ₓ + (1 − c)·k kᵀ. (Loops, not closures,
                    // throughout: a closure is compiled apart from its caller and would
                    // lose the AVX2 entry point's target features.)
                    let mut mm = [zero; 9];
                    for (e, me) in mm.iter_mut().enumerate() {
                        let (a, b) = (e / 3, e % 3);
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
                        *me = diag + s * cross + outer;
                    }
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
                        let dir = r[3 * i] * V::splat(k[0])
                            + r[3 * i + 1] * V::splat(k[1])
                            + r[3 * i + 2] * V::splat(k[2]);
                        *ti = dir.mul_add(q, *ti);
                    }
                }
            }
            frames.push(Frame { r, t });
        }
    }

    #[inline(always)]
    fn place<V: Lane>(frame: &Frame<V>, local: &[f32; 4]) -> [V; 3] {
        let (x, y, z) = (V::splat(local[0]), V::splat(local[1]), V::splat(local[2]));
        let mut out = frame.t;
        for (i, o) in out.iter_mut().enumerate() {
            *o = frame.r[3 * i].mul_add(
                x,
                frame.r[3 * i + 1].mul_add(y, frame.r[3 * i + 2].mul_add(z, *o)),
            );
        }
        out
    }

    /// Every sphere's world centre per lane, `[x, y, z]` rows, in the model's sphere
    /// order (the vectorised counterpart of [`ArmModel::sphere_centers`]).
    ///
    /// # Panics
    /// When the block does not have one row per joint.
    #[allow(unsafe_code)]
    pub fn sphere_centers(&self, block: &[f32x8]) -> Vec<[f32x8; 3]> {
        assert_eq!(block.len(), self.dof, "a block has one row per joint");
        match self.simd {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `simd` is Avx2 only where the CPU has AVX2 and FMA.
            SimdLevel::Avx2 => unsafe { self.sphere_centers_avx2(block) },
            _ => self.sphere_centers_in::<f32x8>(block),
        }
    }

    #[allow(unsafe_code)]
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sphere_centers_avx2(&self, block: &[f32x8]) -> Vec<[f32x8; 3]> {
        self.sphere_centers_in::<Avx>(block)
    }

    #[inline(always)]
    fn sphere_centers_in<V: Lane>(&self, block: &[f32x8]) -> Vec<[f32x8; 3]> {
        let mut frames = Vec::new();
        self.frames::<V>(block, &mut frames);
        let mut out = vec![[f32x8::ZERO; 3]; self.spheres.len()];
        for l in &self.links {
            for s in l.spheres.clone() {
                let [x, y, z] = Self::place(&frames[l.frame], &self.spheres[s]);
                out[s] = [x.store(), y.store(), z.store()];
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
        self.dispatch::<true>(env, block) != 0
    }

    /// Which lanes collide, checked completely per lane. Joint limits are not checked.
    ///
    /// # Panics
    /// When the block does not have one row per joint.
    pub fn collision_mask(&self, env: &LaneEnvironment, block: &[f32x8]) -> [bool; LANES] {
        let m = self.dispatch::<false>(env, block);
        std::array::from_fn(|l| m & (1 << l) != 0)
    }

    /// The one branch on the SIMD level: everything below it is compiled once per level
    /// (inlined into the level's entry function) and calls no other dispatch.
    #[allow(unsafe_code)]
    fn dispatch<const ANY: bool>(&self, env: &LaneEnvironment, block: &[f32x8]) -> u32 {
        assert_eq!(block.len(), self.dof, "a block has one row per joint");
        match self.simd {
            #[cfg(target_arch = "x86_64")]
            SimdLevel::Avx2 => SCRATCH_AVX.with(|s| {
                // SAFETY: `simd` is Avx2 only where the CPU has AVX2 and FMA.
                unsafe { self.check_avx2::<ANY>(env, block, &mut s.borrow_mut()) }
            }),
            _ => SCRATCH.with(|s| {
                self.check::<f32x8, ANY>(env, block, &mut s.borrow_mut())
                    .to_bitmask()
            }),
        }
    }

    #[allow(unsafe_code)]
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn check_avx2<const ANY: bool>(
        &self,
        env: &LaneEnvironment,
        block: &[f32x8],
        s: &mut Scratch<Avx>,
    ) -> u32 {
        self.check::<Avx, ANY>(env, block, s).to_bitmask()
    }

    #[inline(always)]
    fn check<V: Lane, const ANY: bool>(
        &self,
        env: &LaneEnvironment,
        block: &[f32x8],
        s: &mut Scratch<V>,
    ) -> V {
        self.frames::<V>(block, &mut s.frames);
        s.placed.clear();
        s.placed.resize(self.links.len(), false);
        s.world.resize(self.spheres.len(), [V::splat(0.0); 3]);
        s.bounds.clear();
        for l in &self.links {
            s.bounds.push(Self::place(&s.frames[l.frame], &l.bound));
        }
        let mut hit = V::splat(0.0);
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
            let br = V::splat(link.bound[3]);
            // How far from the base origin any lane's link can reach.
            let reach = dist2(&[bx, by, bz], &[V::splat(0.0); 3])
                .sqrt()
                .store()
                .to_array()
                .into_iter()
                .fold(0.0f32, f32::max)
                + link.bound[3];
            macro_rules! kind {
                ($items:expr) => {
                    hit |= self.link_env::<_, V, ANY>(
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
            let rr = V::splat(la.bound[3] + lb.bound[3]);
            let near = dist2(&s.bounds[a], &s.bounds[b]).simd_lt(rr * rr) & !hit;
            if !near.any() {
                continue;
            }
            self.ensure_placed(a, s);
            self.ensure_placed(b, s);
            let rb = V::splat(lb.bound[3]);
            for i in la.spheres.clone() {
                // Sphere i against b's bounding sphere before b's spheres.
                let ri = V::splat(self.spheres[i][3]);
                let reach = ri + rb;
                if !(dist2(&s.world[i], &s.bounds[b]).simd_lt(reach * reach) & near).any() {
                    continue;
                }
                for k in lb.spheres.clone() {
                    let rr = V::splat(self.spheres[i][3] + self.spheres[k][3]);
                    hit |= dist2(&s.world[i], &s.world[k]).simd_lt(rr * rr);
                }
                done!();
            }
        }
        hit
    }

    #[inline(always)]
    fn ensure_placed<V: Lane>(&self, li: usize, s: &mut Scratch<V>) {
        if !s.placed[li] {
            let l = &self.links[li];
            for k in l.spheres.clone() {
                s.world[k] = Self::place(&s.frames[l.frame], &self.spheres[k]);
            }
            s.placed[li] = true;
        }
    }

    /// The lanes (among `open`) where a sphere of link `li` hits an obstacle of `items`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn link_env<T: LaneShape, V: Lane, const ANY: bool>(
        &self,
        items: &[Near<T>],
        li: usize,
        bound: [V; 3],
        bound_r: V,
        reach: f32,
        s: &mut Scratch<V>,
        open: V,
    ) -> V {
        let mut hit = V::splat(0.0);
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
                hit |= o.hits(&s.world[k], V::splat(self.spheres[k][3]));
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

#[inline(always)]
fn dist2<V: Lane>(a: &[V; 3], b: &[V; 3]) -> V {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx.mul_add(dx, dy.mul_add(dy, dz * dz))
}

struct Scratch<V> {
    frames: Vec<Frame<V>>,
    world: Vec<[V; 3]>,
    placed: Vec<bool>,
    bounds: Vec<[V; 3]>,
}

impl<V> Scratch<V> {
    const fn new() -> Self {
        Scratch {
            frames: Vec::new(),
            world: Vec::new(),
            placed: Vec::new(),
            bounds: Vec::new(),
        }
    }
}

thread_local! {
    // Reused between calls so that a check allocates nothing; one per SIMD level.
    static SCRATCH: RefCell<Scratch<f32x8>> = const { RefCell::new(Scratch::new()) };
}

#[cfg(target_arch = "x86_64")]
thread_local! {
    static SCRATCH_AVX: RefCell<Scratch<Avx>> = const { RefCell::new(Scratch::new()) };
}

/// Loads three broadcast rows.
#[inline(always)]
fn load3<V: Lane>(v: &[f32x8; 3]) -> [V; 3] {
    [V::load(v[0]), V::load(v[1]), V::load(v[2])]
}

/// Loads nine broadcast entries.
#[inline(always)]
fn load9<V: Lane>(v: &[f32x8; 9]) -> [V; 9] {
    let mut out = [V::splat(0.0); 9];
    for (o, x) in out.iter_mut().zip(v) {
        *o = V::load(*x);
    }
    out
}

trait LaneShape {
    /// The lanes where the sphere (centre `c`, radius `r`) overlaps the shape.
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V;
}

#[derive(Clone, Copy, Debug)]
struct LaneSphere {
    c: [f32x8; 3],
    r: f32x8,
}

impl LaneShape for LaneSphere {
    #[inline(always)]
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V {
        let s = r + V::load(self.r);
        dist2(c, &load3(&self.c)).simd_lt(s * s)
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
    #[inline(always)]
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V {
        let o = load3::<V>(&self.c);
        let d = [c[0] - o[0], c[1] - o[1], c[2] - o[2]];
        let ax = load9::<V>(&self.axes);
        let mut acc = V::splat(0.0);
        for i in 0..3 {
            let u = ax[3 * i].mul_add(d[0], ax[3 * i + 1].mul_add(d[1], ax[3 * i + 2] * d[2]));
            let e = (u.abs() - V::load(self.h[i])).max(V::splat(0.0));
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
    #[inline(always)]
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V {
        let o = load3::<V>(&self.c);
        let (dx, dy, dz) = (c[0] - o[0], c[1] - o[1], c[2] - o[2]);
        let (cos, sin) = (V::load(self.cos), V::load(self.sin));
        let u = [cos.mul_add(dx, sin * dy), cos.mul_add(dy, -(sin * dx)), dz];
        let mut acc = V::splat(0.0);
        for (ui, hi) in u.iter().zip(&self.h) {
            let e = (ui.abs() - V::load(*hi)).max(V::splat(0.0));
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
    #[inline(always)]
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V {
        let dx = c[0] - V::load(self.x);
        let dy = c[1] - V::load(self.y);
        let dz = c[2] - c[2].max(V::load(self.z_low)).min(V::load(self.z_high));
        let s = r + V::load(self.r);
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
    #[inline(always)]
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V {
        let a = load3::<V>(&self.a);
        let ab = load3::<V>(&self.ab);
        let d = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let proj = d[0].mul_add(ab[0], d[1].mul_add(ab[1], d[2] * ab[2]));
        let t = (proj * V::load(self.inv_len2))
            .max(V::splat(0.0))
            .min(V::splat(1.0));
        let e = [
            ab[0].mul_add(-t, d[0]),
            ab[1].mul_add(-t, d[1]),
            ab[2].mul_add(-t, d[2]),
        ];
        let s = r + V::load(self.r);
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
    #[inline(always)]
    fn hits<V: Lane>(&self, c: &[V; 3], r: V) -> V {
        let o = load3::<V>(&self.c);
        let d = [c[0] - o[0], c[1] - o[1], c[2] - o[2]];
        let ax = load9::<V>(&self.axes);
        let mut u = [V::splat(0.0); 3];
        for (i, ui) in u.iter_mut().enumerate() {
            *ui = ax[3 * i].mul_add(d[0], ax[3 * i + 1].mul_add(d[1], ax[3 * i + 2] * d[2]));
        }
        let radial = u[0].mul_add(u[0], u[1] * u[1]).sqrt();
        let dr = (radial - V::load(self.r)).max(V::splat(0.0));
        let dz = (u[2].abs() - V::load(self.hl)).max(V::splat(0.0));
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
