//! The bodies of piano's fuzz targets, one function per reader.
//!
//! Each takes the fuzzer's bytes, reads them as the format would be read from a file and,
//! where reading succeeds, goes on to what a user would do next (building the planning
//! problem, grounding the task), so the validation behind the reader is fuzzed too. A
//! function returns normally on every input: a panic, an abort, an allocation over
//! libFuzzer's `-rss_limit_mb` or a run over `-timeout` is a finding. The targets in
//! `fuzz_targets/` only call these.

use std::path::Path;

/// Splits an input into a selector byte and the file's bytes: a first byte that is a
/// control or non-ASCII byte (below 0x20 or from 0x80) is the selector, anything else
/// starts the file itself (selector 0), so plain fixture files seed the corpus as they are.
fn selector(data: &[u8]) -> (u8, &[u8]) {
    match data.split_first() {
        Some((&b, rest)) if !(0x20..0x80).contains(&b) => (b, rest),
        _ => (0, data),
    }
}

/// The input as text, or `None` (readers take UTF-8 text; other bytes cannot reach them).
fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A scene file (`docs/scene-format.md`): parse, then build the typed problem of its space
/// (chains of any joint count), check its start and goal as `piano check` does, then
/// build the kinodynamic problem if it has a `system`.
pub fn scene_json(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(scene) = piano_collision::scene::Scene::parse(text, "fuzz.scene.json", None) else {
        return;
    };
    let _ = scene.problem().map(drop);
    let _ = scene.check_endpoints();
    let _ = piano_kinodynamic::spec::problem_from_scene(&scene);
}

/// A unit cube as a Wavefront OBJ: the robot and the world of the fuzzed `.cfg` files,
/// which name mesh files of their own that the target does not read.
const CUBE_OBJ: &[u8] = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

/// An OMPL.app `.cfg` problem file: the INI layer, then the problem it describes (with a
/// unit cube for each of its meshes), its SE(2) or SE(3) planning problem, and, for a
/// control problem, the kinodynamic problem with its propagation keys.
pub fn omplapp_cfg(data: &[u8]) {
    use piano_collision::omplapp::{CfgFile, OmplAppProblem, OmplSpace};
    let Some(text) = text(data) else { return };
    let Ok(cfg) = CfgFile::parse(text, "fuzz.cfg") else {
        return;
    };
    let cube = || piano_collision::TriangleMesh::parse_obj(CUBE_OBJ, "cube.obj");
    let (Ok(robot), Ok(world)) = (cube(), cube()) else {
        unreachable!("the built-in cube is a valid mesh");
    };
    let centre = piano_geom::Vec3::new(0.5, 0.5, 0.5);
    let Ok(problem) = OmplAppProblem::from_cfg(&cfg, "fuzz.cfg", robot, world, centre) else {
        return;
    };
    match problem.space {
        OmplSpace::SE2 => drop(problem.se2_problem()),
        OmplSpace::SE3 => drop(problem.se3_problem()),
    }
    let _ = piano_kinodynamic::spec::problem_from_parsed_cfg(&problem, &cfg, None);
}

/// A Moving AI `.map` file.
pub fn movingai_map(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let _ = piano_search::grid::Grid::parse_movingai(text, Path::new("fuzz.map"));
}

/// A Moving AI `.scen` file.
pub fn movingai_scen(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let _ = piano_search::grid::parse_scenarios(text, Path::new("fuzz.scen"));
}

/// The grounding budget of the [`pddl`] target, as `piano pddl` grounds within its
/// `--time-limit` and `--memory-limit`: a few kilobytes of PDDL can legitimately ask for
/// millions of operators (a mutated Sokoban whose push lost its adjacency precondition
/// found 990 000 in 5 s), so an unbounded grounding is a hang of the harness, not of
/// the reader. The time limit stays well under libFuzzer's `-timeout`.
const PDDL_GROUNDING: piano_task::Limits = piano_task::Limits {
    time: Some(std::time::Duration::from_secs(2)),
    max_expansions: None,
    max_memory_bytes: Some(256 << 20),
    clock: None,
};

/// A PDDL domain and problem, separated by the first NUL byte (a domain alone when there
/// is none): parse both, then ground within [`PDDL_GROUNDING`].
pub fn pddl(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let (domain_text, problem_text) = text.split_once('\0').unwrap_or((text, ""));
    let Ok(domain) = piano_task::pddl::parse_domain(domain_text, "fuzz-domain.pddl") else {
        return;
    };
    let Ok(problem) = piano_task::pddl::parse_problem(problem_text, "fuzz-problem.pddl", &domain)
    else {
        return;
    };
    let _ = piano_task::ground_with(&domain, &problem, &PDDL_GROUNDING);
}

/// A Cassandra `.pomdp` model as file bytes: plain text, or gzip when the bytes say so
/// (the reader limits the decompressed size).
pub fn pomdp(data: &[u8]) {
    use piano_uncertainty::pomdp::{ModelOptions, parse_pomdp_bytes};
    let _ = parse_pomdp_bytes(data, "fuzz.pomdp", &ModelOptions::default());
}

/// A Wavefront OBJ mesh (scene and OMPL.app meshes).
pub fn obj_mesh(data: &[u8]) {
    let _ = piano_collision::TriangleMesh::parse_obj(data, "fuzz.obj");
}

/// A robot arm: the same bytes read as its URDF (kinematics and spheres) and, after a NUL
/// byte, its SRDF (disabled collision pairs); then the arm model built from them.
pub fn arm_urdf(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let (urdf, srdf) = text.split_once('\0').unwrap_or((text, ""));
    let srdf = (!srdf.is_empty()).then_some((srdf, "fuzz.srdf"));
    let _ = piano_arm::ArmModel::from_texts((urdf, "fuzz.urdf"), (urdf, "fuzz.urdf"), srdf);
}

/// A MotionBenchMaker-style problem set (JSON).
pub fn mbm_problems(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let _ = piano_arm::ProblemSet::parse(text, "fuzz.json");
}

/// An MDP file as bytes (piano's JSON format).
pub fn mdp_json(data: &[u8]) {
    let _ = piano_uncertainty::mdp::parse_mdp_bytes(data, "fuzz.mdp.json");
}

/// A policy file's bytes as `piano` reads them: SARSOP's `.policy` XML, or that XML
/// gzip-compressed (the reader limits the unpacked size).
pub fn sarsop_policy(data: &[u8]) {
    let _ = piano_uncertainty::pomdp::AlphaPolicy::from_bytes(data, "fuzz.policy");
}

/// An SRDF on its own (disabled collision pairs), then with the tree-shaped test robot
/// of `fixtures/arm/robots/tree.urdf`, whose link names the pairs must use.
pub fn arm_srdf(data: &[u8]) {
    const TREE: &str = include_str!("../../fixtures/arm/robots/tree.urdf");
    let Some(text) = text(data) else { return };
    if piano_arm::DisabledPairs::from_srdf(text, "fuzz.srdf").is_err() {
        return;
    }
    let _ = piano_arm::ArmModel::from_texts(
        (TREE, "tree.urdf"),
        (TREE, "tree.urdf"),
        Some((text, "fuzz.srdf")),
    );
}

/// A `.pomdp` model as a gzip file: the bytes are compressed first, so every input
/// reaches the reader through the gzip path with well-formed compressed data (the
/// `pomdp` target sees corrupt gzip streams).
pub fn pomdp_gz(data: &[u8]) {
    use piano_uncertainty::pomdp::{ModelOptions, parse_pomdp_bytes};
    use std::io::Write;
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    let Ok(bytes) = gz.write_all(data).and_then(|()| gz.finish()) else {
        return;
    };
    let _ = parse_pomdp_bytes(&bytes, "fuzz.pomdp.gz", &ModelOptions::default());
}

/// The domains and problems a fuzzed plan file is checked against: the Sussman anomaly
/// (untyped, unit costs) and elevators with action costs (typed, numeric costs).
const PLAN_TASKS: [(&str, &str); 2] = [
    (
        include_str!("../../fixtures/pddl/blocksworld/domain.pddl"),
        include_str!("../../fixtures/pddl/blocksworld/p00-sussman.pddl"),
    ),
    (
        include_str!("../../fixtures/pddl/extra/elevators-opt08-costs/domain.pddl"),
        include_str!("../../fixtures/pddl/extra/elevators-opt08-costs/p01.pddl"),
    ),
];

/// The parsed and grounded [`PLAN_TASKS`], built once per fuzzing process.
fn plan_tasks() -> &'static [(
    piano_task::pddl::Domain,
    piano_task::pddl::Problem,
    piano_task::Task,
)] {
    static TASKS: std::sync::OnceLock<
        Vec<(
            piano_task::pddl::Domain,
            piano_task::pddl::Problem,
            piano_task::Task,
        )>,
    > = std::sync::OnceLock::new();
    TASKS.get_or_init(|| {
        PLAN_TASKS
            .iter()
            .map(|(d, p)| {
                let domain =
                    piano_task::pddl::parse_domain(d, "domain.pddl").expect("fixture domain");
                let problem = piano_task::pddl::parse_problem(p, "problem.pddl", &domain)
                    .expect("fixture problem");
                let task = piano_task::ground(&domain, &problem).expect("fixture grounds");
                (domain, problem, task)
            })
            .collect()
    })
}

/// A plan file (`piano pddl --validate`): the [`selector`] byte picks one of
/// [`PLAN_TASKS`], the rest is read as the plan. A plan that reads is validated twice, on the ground task and
/// directly on the PDDL (independent of the grounder); the two verdicts must agree — a
/// disagreement is a wrong answer of one of them and fails the target.
pub fn pddl_plan(data: &[u8]) {
    let (pick, rest) = selector(data);
    let Some(text) = text(rest) else { return };
    let tasks = plan_tasks();
    let (domain, problem, task) = &tasks[usize::from(pick) % tasks.len()];
    let Ok(steps) = piano_task::pddl::parse_plan(text, "fuzz.plan") else {
        return;
    };
    let direct = piano_task::validate_pddl(domain, problem, &steps);
    let grounded =
        piano_task::plan_indices(task, &steps).and_then(|plan| piano_task::validate(task, &plan));
    match (&direct, &grounded) {
        (Ok(a), Ok(b)) => assert_eq!(a, b, "the two validators report different plans"),
        (Err(_), Err(_)) => {}
        _ => panic!("validators disagree: direct {direct:?}, grounded {grounded:?}"),
    }
}

/// A visibility-graph problem file (`piano visgraph`, `piano bug`): the [`selector`] byte
/// picks a bug algorithm (Bug0, Bug1, Bug2) and whether the obstacles are grown by a disc
/// (bit 0x80), the rest is the JSON. A file that reads is solved by the visibility graph (the exact
/// shortest path) and simulated by the bug algorithm in the same world; a bug run that
/// reaches the goal must find a path no shorter than the shortest one, in a world where
/// the visibility graph found one — otherwise one of them is wrong and the target fails.
pub fn visgraph_json(data: &[u8]) {
    use piano_bug::{Algorithm, BugParams, Status, World, simulate};
    use piano_search::visgraph::{Method, VisgraphFile, VisibilityGraph, grow_obstacles};
    let (pick, rest) = selector(data);
    let Some(text) = text(rest) else { return };
    let Ok(problem) = VisgraphFile::parse(text, "fuzz.json") else {
        return;
    };
    let obstacles = if pick & 0x80 != 0 {
        match grow_obstacles(&problem.obstacles, 0.25, 8) {
            Ok(grown) => grown,
            Err(_) => return,
        }
    } else {
        problem.obstacles
    };
    let Ok(graph) = VisibilityGraph::build(&obstacles, problem.start, problem.goal, Method::Auto)
    else {
        return;
    };
    let shortest = graph.shortest_path().map(|(_, length)| length);
    let algorithm = [Algorithm::Bug0, Algorithm::Bug1, Algorithm::Bug2][usize::from(pick & 3) % 3];
    let Ok(world) = World::new(obstacles) else {
        return;
    };
    let Ok(run) = simulate(
        &world,
        problem.start,
        problem.goal,
        algorithm,
        &BugParams::default(),
    ) else {
        return;
    };
    if run.status == Status::Reached {
        let Some(shortest) = shortest else {
            panic!("{algorithm:?} reached a goal the visibility graph finds unreachable");
        };
        assert!(
            run.length >= shortest * (1.0 - 1e-9) - 1e-9,
            "{algorithm:?} drove {} but the shortest path is {shortest}",
            run.length
        );
    }
}

/// A TAMP scene (`*.tamp.json`, `docs/modules/08…`): read alone, then bound to the blocked
/// domain and its two-block problem from `fixtures/tamp/blocked` as `piano tamp` binds
/// them (every block, slot and action of the binding checked against the PDDL).
pub fn tamp_scene(data: &[u8]) {
    let Some(text) = text(data) else { return };
    if piano_tamp::Scene::parse(text, "fuzz.tamp.json").is_err() {
        return;
    }
    let _ = piano_tamp::Problem::parse(
        include_str!("../../fixtures/tamp/blocked/domain.pddl"),
        "domain.pddl",
        include_str!("../../fixtures/tamp/blocked/blocked-2.pddl"),
        "blocked-2.pddl",
        text,
        "fuzz.tamp.json",
    );
}

/// The planar training and test problems of `fixtures/learn` as learning tasks, built
/// once per fuzzing process.
fn plane_tasks() -> &'static [piano_learn::Task<2>] {
    static TASKS: std::sync::OnceLock<Vec<piano_learn::Task<2>>> = std::sync::OnceLock::new();
    TASKS.get_or_init(|| {
        let family = piano_learn::plane::PlaneFamily::parse(
            include_str!("../../fixtures/learn/passages_test.json"),
            "passages_test.json",
        )
        .expect("fixture family");
        let name = family.family.clone();
        family
            .problems
            .iter()
            .take(4)
            .map(|p| piano_learn::plane::task(p, &name))
            .collect()
    })
}

/// An experience database (`docs/learn-format.md`): read, then, for a planar database,
/// both retrievals (local primitives and whole paths) on planar test problems, as
/// `piano learn eval` does before planning.
pub fn learn_db(data: &[u8]) {
    use piano_learn::sampler::{experience_centres, local_centres};
    let Some(text) = text(data) else { return };
    let Ok(db) = piano_learn::ExperienceDb::parse(text, "fuzz-db.json") else {
        return;
    };
    if db.dof != 2 {
        return;
    }
    for task in plane_tasks() {
        let _ = local_centres::<2>(&db, &task.workspace);
        let _ = experience_centres::<2>(&db, &task.start, &task.goals, &task.workspace);
    }
}

/// A planar problem family (`fixtures/learn/*.json`): read, then each problem as a
/// learning task.
pub fn learn_family(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(family) = piano_learn::plane::PlaneFamily::parse(text, "fuzz-family.json") else {
        return;
    };
    for p in &family.problems {
        let _ = piano_learn::plane::task(p, &family.family);
    }
}

/// An OMPL.app mesh read the way assimp delivers it (`piano_collision::omplapp_mesh`):
/// the [`selector`] byte picks OBJ, COLLADA, STL or OFF (0–3); without one the format is
/// told from the text's start, so the fixture meshes seed the corpus as they are.
pub fn omplapp_mesh(data: &[u8]) {
    use piano_collision::omplapp_mesh::{MeshFormat, OmplAppMesh};
    let formats = [
        MeshFormat::Obj,
        MeshFormat::Collada,
        MeshFormat::Stl,
        MeshFormat::Off,
    ];
    let (pick, rest) = selector(data);
    let format = if rest.len() == data.len() {
        let head = String::from_utf8_lossy(&data[..data.len().min(16)]).to_ascii_lowercase();
        let head = head.trim_start();
        if head.starts_with('<') {
            MeshFormat::Collada
        } else if head.starts_with("solid") {
            MeshFormat::Stl
        } else if head.starts_with("off") {
            MeshFormat::Off
        } else {
            MeshFormat::Obj
        }
    } else {
        formats[usize::from(pick) % formats.len()]
    };
    let _ = OmplAppMesh::parse(rest, "fuzz-mesh", format);
}
