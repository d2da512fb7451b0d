//! Seeded OMPL.app-style problems: walls with gaps and clutter, in SE(2) and SE(3).
//!
//! A [`GeneratedProblem`] is what a user of OMPL.app would write by hand: a robot mesh, an
//! environment mesh and a `.cfg` naming them, with the start, the goal and the position
//! bounds. Both OMPL.app (and the OMPL harness, `../shared/tools/ompl-bench`) and piano
//! ([`crate::omplapp::OmplAppProblem::load`]) read the written files; the robot's
//! reference point is the one OMPL.app computes from the mesh, so the cfg carries no
//! `robot_centre` key. The same [`GeneratorSpec`] always gives the same bytes.
//!
//! The layouts:
//! * [`Layout::Walls`]: slabs across the x axis, each pierced by one gap (a slot through
//!   the whole height in SE(2), a square window in SE(3)) a little wider than the robot's
//!   cross-section, so the robot must turn to pass lengthwise; start before the first
//!   wall, goal after the last, both turned at random.
//! * [`Layout::Clutter`]: boxes of random size scattered between start and goal, kept
//!   clear of both.
//!
//! The environment is always a Wavefront `.obj` (one object, one quad per box face); the
//! robot is a binary `.stl` for walls (one rod) and an `.obj` for clutter (an L of two
//! boxes, two objects, whose vertex mean is not the centre of its bounding box). Every
//! coordinate is written with three decimals.
//!
//! ```
//! use piano_collision::omplapp_gen::{GeneratorSpec, Layout};
//! use piano_collision::omplapp::OmplSpace;
//!
//! let p = GeneratorSpec { layout: Layout::Walls, space: OmplSpace::SE2, seed: 1 }.generate();
//! assert_eq!(p.name, "walls_se2_1");
//! assert!(p.cfg.contains("robot = walls_se2_1_robot.stl"));
//! let again = GeneratorSpec { layout: Layout::Walls, space: OmplSpace::SE2, seed: 1 }.generate();
//! assert_eq!(p.world_bytes, again.world_bytes);
//! ```

use crate::omplapp::OmplSpace;
use piano_cspace::{Real, Rng, SeededRng, seeded_rng};
use piano_geom::Vec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The arrangement of obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Walls across the x axis, each with one gap.
    Walls,
    /// Random boxes between start and goal.
    Clutter,
}

impl Layout {
    /// The layout's name in problem names (`walls`, `clutter`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Walls => "walls",
            Self::Clutter => "clutter",
        }
    }
}

/// What to generate: a layout, a space and a seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GeneratorSpec {
    /// The arrangement of obstacles.
    pub layout: Layout,
    /// SE(2) (a planar problem: 3D meshes moved in the plane z = 0) or SE(3).
    pub space: OmplSpace,
    /// The seed; the same spec gives the same files.
    pub seed: u64,
}

/// The standard set the tests and `cargo xtask bench --suite omplapp` (without `--data`)
/// use: both layouts in both spaces, seeds 1 and 2, in this order.
pub fn standard_set() -> Vec<GeneratorSpec> {
    let mut out = Vec::new();
    for space in [OmplSpace::SE2, OmplSpace::SE3] {
        for layout in [Layout::Walls, Layout::Clutter] {
            for seed in 1..=2 {
                out.push(GeneratorSpec {
                    layout,
                    space,
                    seed,
                });
            }
        }
    }
    out
}

/// A generated problem: the cfg's text and the two mesh files' names and bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedProblem {
    /// `problem.name`, also the stem of the files (`walls_se2_1`).
    pub name: String,
    /// The `.cfg` text (OMPL.app's keys only).
    pub cfg: String,
    /// The robot mesh's file name (next to the cfg).
    pub robot_file: String,
    /// The robot mesh's bytes.
    pub robot_bytes: Vec<u8>,
    /// The environment mesh's file name (next to the cfg).
    pub world_file: String,
    /// The environment mesh's bytes.
    pub world_bytes: Vec<u8>,
    /// The obstacles as axis-aligned boxes `(min, max)`, as written to the environment.
    pub boxes: Vec<(Vec3, Vec3)>,
}

impl GeneratedProblem {
    /// The cfg's file name (`<name>.cfg`).
    pub fn cfg_file(&self) -> String {
        format!("{}.cfg", self.name)
    }

    /// Writes the cfg and both meshes into `dir` (created if missing) and returns the
    /// cfg's path.
    ///
    /// # Errors
    /// The IO error, with the path that failed in its message.
    pub fn write(&self, dir: &Path) -> std::io::Result<PathBuf> {
        let with_path = |p: &Path, e: std::io::Error| {
            std::io::Error::new(e.kind(), format!("{}: {e}", p.display()))
        };
        std::fs::create_dir_all(dir).map_err(|e| with_path(dir, e))?;
        for (file, bytes) in [
            (self.robot_file.as_str(), self.robot_bytes.as_slice()),
            (self.world_file.as_str(), self.world_bytes.as_slice()),
            (self.cfg_file().as_str(), self.cfg.as_bytes()),
        ] {
            let p = dir.join(file);
            std::fs::write(&p, bytes).map_err(|e| with_path(&p, e))?;
        }
        Ok(dir.join(self.cfg_file()))
    }

    /// The same problem with another start and goal (`[x, y, yaw]` in SE(2); `[x, y, z,
    /// ax, ay, az, angle]`, an axis and an angle, in SE(3)), under `name`; the meshes stay
    /// those of `self`. Used to ask both checkers about chosen states.
    pub fn with_start_goal(&self, name: &str, start: &[Real], goal: &[Real]) -> Self {
        let mut out = self.clone();
        out.name = name.to_string();
        let mut cfg = String::new();
        for line in self.cfg.lines() {
            let key = line.split('=').next().unwrap_or("").trim();
            if key.starts_with("start.") || key.starts_with("goal.") {
                continue;
            }
            if key == "name" {
                writeln!(cfg, "name = {name}").unwrap();
                write_state(&mut cfg, "start", start);
                write_state(&mut cfg, "goal", goal);
                continue;
            }
            writeln!(cfg, "{line}").unwrap();
        }
        out.cfg = cfg;
        out
    }
}

/// `start.x = …` lines of a state (see [`GeneratedProblem::with_start_goal`]).
fn write_state(cfg: &mut String, prefix: &str, s: &[Real]) {
    let keys: &[&str] = if s.len() == 3 {
        &["x", "y", "theta"]
    } else {
        &["x", "y", "z", "axis.x", "axis.y", "axis.z", "theta"]
    };
    for (k, v) in keys.iter().zip(s) {
        writeln!(cfg, "{prefix}.{k} = {v:.4}").unwrap();
    }
}

/// The corners of a box as OBJ/STL writes them: bit 0 picks x, bit 1 y, bit 2 z.
fn corners(lo: Vec3, hi: Vec3) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// The six faces of a box as corner indices, counter-clockwise seen from outside
/// (outward normals −x, +x, −y, +y, −z, +z).
const FACES: [[usize; 4]; 6] = [
    [0, 4, 6, 2],
    [1, 3, 7, 5],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 2, 3, 1],
    [4, 5, 7, 6],
];

/// Rounds to the three decimals the files carry, so that what is written is what the
/// generator reasoned about.
fn r3(x: Real) -> Real {
    (x * 1000.0).round() / 1000.0
}

fn r3v(v: Vec3) -> Vec3 {
    Vec3::new(r3(v.x), r3(v.y), r3(v.z))
}

/// An OBJ file of boxes: one object per group (`o` line), a quad per face.
fn obj(groups: &[(&str, &[(Vec3, Vec3)])]) -> Vec<u8> {
    let mut s = String::from("# generated by piano_collision::omplapp_gen\n");
    let mut base = 1;
    for (name, boxes) in groups {
        writeln!(s, "o {name}").unwrap();
        for (lo, hi) in *boxes {
            for c in corners(*lo, *hi) {
                writeln!(s, "v {:.3} {:.3} {:.3}", c.x, c.y, c.z).unwrap();
            }
            for f in FACES {
                writeln!(
                    s,
                    "f {} {} {} {}",
                    base + f[0],
                    base + f[1],
                    base + f[2],
                    base + f[3]
                )
                .unwrap();
            }
            base += 8;
        }
    }
    s.into_bytes()
}

/// A binary STL file of boxes (two triangles per face, each with its unit normal).
fn stl(boxes: &[(Vec3, Vec3)]) -> Vec<u8> {
    let mut header = [b' '; 80];
    let tag = b"piano_collision::omplapp_gen";
    header[..tag.len()].copy_from_slice(tag);
    let mut out = header.to_vec();
    out.extend_from_slice(&(boxes.len() as u32 * 12).to_le_bytes());
    let f32s = |out: &mut Vec<u8>, v: Vec3| {
        for x in [v.x, v.y, v.z] {
            out.extend_from_slice(&(x as f32).to_le_bytes());
        }
    };
    for (lo, hi) in boxes {
        let c = corners(*lo, *hi);
        for f in FACES {
            for t in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
                let n = (c[t[1]] - c[t[0]]).cross(c[t[2]] - c[t[0]]).normalize();
                f32s(&mut out, n);
                for i in t {
                    f32s(&mut out, c[i]);
                }
                out.extend_from_slice(&0u16.to_le_bytes());
            }
        }
    }
    out
}

/// Clutter keeps every box out of the cube of this half-width around the start's and
/// the goal's position; the robot reaches less than 2.9 from its reference point, so it
/// is free there in any orientation.
const CLEAR: Real = 4.0;

/// The range of a wall's gap width: a slot in SE(2), the side of a square window in
/// SE(3) (the rod is 1 wide; a window needs room for turning in two directions).
fn gap_range(space: OmplSpace) -> (Real, Real) {
    match space {
        OmplSpace::SE2 => (1.6, 2.4),
        OmplSpace::SE3 => (3.0, 4.0),
    }
}

/// A uniform number in `[lo, hi)` from the top 53 bits of the generator's next word.
fn uniform(rng: &mut SeededRng, lo: Real, hi: Real) -> Real {
    let unit = (rng.next_u64() >> 11) as Real * (1.0 / (1u64 << 53) as Real);
    lo + (hi - lo) * unit
}

fn overlaps(a: &(Vec3, Vec3), b: &(Vec3, Vec3)) -> bool {
    a.0.x < b.1.x
        && b.0.x < a.1.x
        && a.0.y < b.1.y
        && b.0.y < a.1.y
        && a.0.z < b.1.z
        && b.0.z < a.1.z
}

impl GeneratorSpec {
    /// The problem's name: `<layout>_<se2|se3>_<seed>`.
    pub fn name(&self) -> String {
        let space = match self.space {
            OmplSpace::SE2 => "se2",
            OmplSpace::SE3 => "se3",
        };
        format!("{}_{space}_{}", self.layout.name(), self.seed)
    }

    /// Generates the problem (deterministic in the spec).
    pub fn generate(&self) -> GeneratedProblem {
        let planar = self.space == OmplSpace::SE2;
        let mut rng =
            seeded_rng(self.seed ^ ((self.layout as u64) << 40) ^ ((planar as u64) << 41));
        // The volume the reference point may take; in SE(2) the meshes span z ∈ [−1, 1]
        // (walls) and [−0.5, 0.5] (robot), and the robot stays at z = 0.
        let (lo, hi) = if planar {
            (Vec3::new(0.0, 0.0, -1.0), Vec3::new(60.0, 30.0, 1.0))
        } else {
            (Vec3::new(0.0, 0.0, 0.0), Vec3::new(60.0, 20.0, 20.0))
        };
        let mid = (lo + hi) * 0.5;
        let mut boxes: Vec<(Vec3, Vec3)> = Vec::new();
        let (robot_file, robot_bytes): (String, Vec<u8>);
        match self.layout {
            Layout::Walls => {
                // A rod: 4 long, 1 wide (and 1 high in SE(3)); its cross-section passes
                // a gap only lengthwise.
                let rod = (Vec3::new(-2.0, -0.5, -0.5), Vec3::new(2.0, 0.5, 0.5));
                robot_file = format!("{}_robot.stl", self.name());
                robot_bytes = stl(&[rod]);
                let walls = if planar { 3 } else { 2 } + (rng.next_u64() % 2) as usize;
                let spacing = (hi.x - lo.x - 20.0) / walls as Real;
                for w in 0..walls {
                    let x0 = r3(10.0 + spacing * (w as Real + 0.5) + uniform(&mut rng, -1.0, 1.0));
                    let x1 = x0 + 1.0;
                    let (g_lo, g_hi) = gap_range(self.space);
                    let gap = r3(uniform(&mut rng, g_lo, g_hi));
                    let gy = r3(uniform(&mut rng, lo.y + 2.0, hi.y - 2.0 - gap));
                    if planar {
                        boxes.push((Vec3::new(x0, lo.y, lo.z), Vec3::new(x1, gy, hi.z)));
                        boxes.push((Vec3::new(x0, gy + gap, lo.z), Vec3::new(x1, hi.y, hi.z)));
                    } else {
                        let gz = r3(uniform(&mut rng, lo.z + 2.0, hi.z - 2.0 - gap));
                        let (y0, y1, z0, z1) = (gy, gy + gap, gz, gz + gap);
                        boxes.push((Vec3::new(x0, lo.y, lo.z), Vec3::new(x1, y0, hi.z)));
                        boxes.push((Vec3::new(x0, y1, lo.z), Vec3::new(x1, hi.y, hi.z)));
                        boxes.push((Vec3::new(x0, y0, lo.z), Vec3::new(x1, y1, z0)));
                        boxes.push((Vec3::new(x0, y0, z1), Vec3::new(x1, y1, hi.z)));
                    }
                }
            }
            Layout::Clutter => {
                // An L: a 3 × 1 bar and a 1 × 2 leg at its end (thickness 1).
                let bar = (Vec3::new(-1.5, -0.5, -0.5), Vec3::new(1.5, 0.5, 0.5));
                let leg = (Vec3::new(0.5, 0.5, -0.5), Vec3::new(1.5, 2.0, 0.5));
                robot_file = format!("{}_robot.obj", self.name());
                robot_bytes = obj(&[("bar", &[bar]), ("leg", &[leg])]);
                let count = if planar { 28 } else { 150 };
                let keep_clear = [
                    Vec3::new(lo.x + 4.0, mid.y, mid.z),
                    Vec3::new(hi.x - 4.0, mid.y, mid.z),
                ];
                let pad = Vec3::splat(CLEAR);
                while boxes.len() < count {
                    let size = Vec3::new(
                        uniform(&mut rng, 1.5, 5.0),
                        uniform(&mut rng, 1.5, 5.0),
                        if planar {
                            hi.z - lo.z
                        } else {
                            uniform(&mut rng, 1.5, 5.0)
                        },
                    );
                    let c = Vec3::new(
                        uniform(&mut rng, lo.x + 8.0, hi.x - 8.0),
                        uniform(&mut rng, lo.y, hi.y),
                        if planar {
                            mid.z
                        } else {
                            uniform(&mut rng, lo.z, hi.z)
                        },
                    );
                    let b = (r3v(c - size * 0.5), r3v(c + size * 0.5));
                    let clear = keep_clear
                        .iter()
                        .all(|k| !overlaps(&b, &(*k - pad, *k + pad)));
                    if clear {
                        boxes.push(b);
                    }
                }
            }
        }
        let world_file = format!("{}_env.obj", self.name());
        let world_bytes = obj(&[("env", &boxes)]);
        let mut pose = |x: Real| -> Vec<Real> {
            let angle = r3(uniform(&mut rng, -3.1, 3.1));
            if planar {
                return vec![x, mid.y, angle];
            }
            let a = Vec3::new(
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
            );
            let a = r3v(a.normalize_or(Vec3::X));
            vec![x, mid.y, mid.z, a.x, a.y, a.z, angle]
        };
        let start = pose(lo.x + 4.0);
        let goal = pose(hi.x - 4.0);
        let mut cfg = String::new();
        writeln!(
            cfg,
            "# generated by piano_collision::omplapp_gen ({:?}, {:?}, seed {})\n[problem]",
            self.layout, self.space, self.seed
        )
        .unwrap();
        writeln!(cfg, "name = {}", self.name()).unwrap();
        write_state(&mut cfg, "start", &start);
        write_state(&mut cfg, "goal", &goal);
        writeln!(cfg, "robot = {robot_file}\nworld = {world_file}").unwrap();
        let axes: &[(&str, Real, Real)] = if planar {
            &[("x", lo.x, hi.x), ("y", lo.y, hi.y)]
        } else {
            &[("x", lo.x, hi.x), ("y", lo.y, hi.y), ("z", lo.z, hi.z)]
        };
        for (a, l, h) in axes {
            writeln!(cfg, "volume.min.{a} = {l:.3}\nvolume.max.{a} = {h:.3}").unwrap();
        }
        cfg.push_str("\n[benchmark]\ntime_limit = 10.0\nmem_limit = 10000\nrun_count = 10\n\n[planner]\nrrtconnect=\n");
        GeneratedProblem {
            name: self.name(),
            cfg,
            robot_file,
            robot_bytes,
            world_file,
            world_bytes,
            boxes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_leave_exactly_one_gap_per_wall_wider_than_the_rod() {
        for space in [OmplSpace::SE2, OmplSpace::SE3] {
            let p = GeneratorSpec {
                layout: Layout::Walls,
                space,
                seed: 7,
            }
            .generate();
            let per_wall = if space == OmplSpace::SE2 { 2 } else { 4 };
            assert_eq!(p.boxes.len() % per_wall, 0);
            for wall in p.boxes.chunks(per_wall) {
                // In SE(2) the gap is between the two boxes' y ranges.
                let gap = wall[1].0.y - wall[0].1.y;
                let (g_lo, g_hi) = gap_range(space);
                assert!((g_lo..=g_hi).contains(&gap), "{gap}");
            }
        }
    }

    #[test]
    fn clutter_keeps_start_and_goal_clear_and_is_seeded() {
        let spec = GeneratorSpec {
            layout: Layout::Clutter,
            space: OmplSpace::SE3,
            seed: 3,
        };
        let p = spec.generate();
        assert_eq!(p, spec.generate());
        assert_ne!(
            p.world_bytes,
            GeneratorSpec { seed: 4, ..spec }.generate().world_bytes
        );
        let pad = Vec3::splat(CLEAR);
        for at in [Vec3::new(4.0, 10.0, 10.0), Vec3::new(56.0, 10.0, 10.0)] {
            // The start's and goal's positions are in the cfg.
            assert!(p.cfg.contains(&format!("x = {:.4}", at.x)));
            for b in &p.boxes {
                assert!(!overlaps(b, &(at - pad, at + pad)), "{b:?} near {at:?}");
            }
        }
        // The L's vertices all lie within 2.9 of its vertex mean (any orientation fits).
        let m = crate::omplapp_mesh::OmplAppMesh::parse(
            &p.robot_bytes,
            &p.robot_file,
            crate::omplapp_mesh::MeshFormat::Obj,
        )
        .unwrap();
        let crate::omplapp_mesh::ReferencePoint::Computed { point, .. } = m.reference_point else {
            panic!("{:?}", m.reference_point)
        };
        for v in &m.triangles.vertices {
            assert!((*v - point).length() < 2.9, "{v:?} from {point:?}");
        }
    }
}
