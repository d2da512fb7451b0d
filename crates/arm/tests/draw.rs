//! The pictures of piano_arm::draw: well-formed, one circle per sphere per pose per view
//! at the forward-kinematics positions, byte-stable, and a player page that loads nothing
//! and carries the path.

mod common;

use common::{fixture, fixture_panda};
use piano_arm::draw::{DrawOptions, PLAYER_DATA_ID, orthographic_svg, player_html};
use piano_arm::{ArmError, ArmModel, Environment, ProblemSet};

fn scene() -> (ArmModel, Environment, Vec<Vec<f64>>) {
    let model = fixture_panda();
    let set = ProblemSet::load(&fixture("panda/bookshelf_small.json")).unwrap();
    let p = &set.problems[0];
    let env = set.environment(p);
    let mid: Vec<f64> = p
        .start
        .iter()
        .zip(&p.goals[0])
        .enumerate()
        .map(|(j, (a, b))| (a + b) / 2.0 + if j == 0 { 0.3 } else { 0.0 })
        .collect();
    (model, env, vec![p.start.clone(), mid, p.goals[0].clone()])
}

fn attr(n: &roxmltree::Node, name: &str) -> f64 {
    n.attribute(name).unwrap().parse().unwrap()
}

#[test]
fn svg_has_one_circle_per_sphere_per_pose_per_view_at_the_fk_positions() {
    let (model, env, path) = scene();
    let options = DrawOptions {
        poses: 4,
        ..Default::default()
    };
    let svg = orthographic_svg(&model, &env, &path, &options).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let views: Vec<roxmltree::Node> = doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("svg"))
        .collect();
    assert_eq!(views.len(), 3, "top, front and side");
    // The poses are the path's start, its end and two configurations between, so the
    // start's and the goal's spheres are among the drawn ones.
    let start = model.world_spheres(&path[0]);
    let goal = model.world_spheres(&path[2]);
    for (v, view) in views.iter().enumerate() {
        let arm = view
            .descendants()
            .find(|n| n.attribute("class") == Some("arm"))
            .expect("an arm group");
        let circles: Vec<(f64, f64, f64)> = arm
            .children()
            .filter(|n| n.has_tag_name("circle"))
            .map(|n| (attr(&n, "cx"), attr(&n, "cy"), attr(&n, "r")))
            .collect();
        assert_eq!(circles.len(), 4 * model.spheres().len(), "view {v}");
        // One scale per view: the pixel radius over the world radius is the same for
        // every sphere (within the 0.01 px rounding of the output).
        let mut radii: Vec<f64> = circles.iter().map(|c| c.2).collect();
        radii.sort_by(f64::total_cmp);
        let world: Vec<f64> = {
            let mut w: Vec<f64> = start.iter().map(|s| s.1).collect();
            w.sort_by(f64::total_cmp);
            w
        };
        let scale = radii[radii.len() - 1] / world[world.len() - 1];
        assert!(scale > 10.0, "view {v}: scale {scale}");
        for &r in &radii {
            assert!(
                world.iter().any(|&w| (w * scale - r).abs() < 0.02),
                "view {v}: circle radius {r} px is no sphere radius at {scale} px/m"
            );
        }
        // Relative positions are the FK's: the vector between two spheres of the start
        // pose, projected, times the scale, is the vector between their circles.
        let project = |c: glam::DVec3| match v {
            0 => (c.x, c.y),
            1 => (c.x, c.z),
            _ => (c.y, c.z),
        };
        for pose in [&start, &goal] {
            let (a, b) = (pose[0], pose[pose.len() - 1]);
            let (pa, pb) = (project(a.0), project(b.0));
            let want = ((pb.0 - pa.0) * scale, -(pb.1 - pa.1) * scale);
            let near = |r: f64| {
                circles
                    .iter()
                    .filter(|c| (c.2 - r * scale).abs() < 0.02)
                    .map(|c| (c.0, c.1))
                    .collect::<Vec<_>>()
            };
            let ca = near(a.1);
            let cb = near(b.1);
            let found = ca.iter().any(|x| {
                cb.iter().any(|y| {
                    // The scale is estimated from radii rounded to 0.01 px: 0.2% slack.
                    (y.0 - x.0 - want.0).abs() < 0.03 + 2e-3 * want.0.abs()
                        && (y.1 - x.1 - want.1).abs() < 0.03 + 2e-3 * want.1.abs()
                })
            });
            assert!(found, "view {v}: no circle pair at the FK offset {want:?}");
        }
    }
}

#[test]
fn pictures_are_byte_stable_and_follow_the_input() {
    let (model, env, path) = scene();
    let o = DrawOptions::default();
    let a = orthographic_svg(&model, &env, &path, &o).unwrap();
    let b = orthographic_svg(&model, &env, &path, &o).unwrap();
    assert_eq!(a, b);
    let h1 = player_html(&model, &env, &path, &o).unwrap();
    let h2 = player_html(&model, &env, &path, &o).unwrap();
    assert_eq!(h1, h2);
    let other = vec![path[0].clone(), path[2].clone()];
    assert_ne!(a, orthographic_svg(&model, &env, &other, &o).unwrap());
    assert_ne!(h1, player_html(&model, &env, &other, &o).unwrap());
}

fn embedded_json(html: &str) -> serde_json::Value {
    let open = format!("<script type=\"application/json\" id=\"{PLAYER_DATA_ID}\">");
    let start = html.find(&open).expect("the data element") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the embedded JSON parses")
}

#[test]
fn player_loads_nothing_and_embeds_the_path() {
    let (model, env, path) = scene();
    let o = DrawOptions {
        frames: 30,
        title: "a </script> title & more".into(),
        ..Default::default()
    };
    let html = player_html(&model, &env, &path, &o).unwrap();
    let lower = html.to_ascii_lowercase();
    for bad in ["http://", "https://", "src=", "href=", "@import", "url("] {
        assert!(
            !lower.contains(bad),
            "the page refers to something outside: {bad}"
        );
    }
    let data = embedded_json(&html);
    let got: Vec<Vec<f64>> = serde_json::from_value(data["path"].clone()).unwrap();
    assert_eq!(got, path, "the path's configurations, exactly");
    assert_eq!(data["title"], "a </script> title & more");
    let frames = data["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 30);
    // The first and last frames are the FK of the start and the goal (to 0.1 mm).
    for (f, q) in [(&frames[0], &path[0]), (&frames[29], &path[2])] {
        let want = model.sphere_centers(q);
        let got: Vec<[f64; 4]> = serde_json::from_value(f.clone()).unwrap();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            for k in 0..4 {
                assert!((g[k] - w[k]).abs() <= 0.5e-4 + 1e-12, "{g:?} vs {w:?}");
            }
        }
    }
    assert_eq!(data["trace"].as_array().unwrap().len(), 30);
    assert_eq!(
        data["obstacles"].as_array().unwrap().len(),
        env.obstacles.len()
    );
}

#[test]
fn bad_paths_and_options_are_errors() {
    let (model, env, path) = scene();
    let o = DrawOptions::default();
    let empty: Vec<Vec<f64>> = Vec::new();
    assert!(matches!(
        orthographic_svg(&model, &env, &empty, &o),
        Err(ArmError::BadPath { .. })
    ));
    let short = vec![vec![0.0; 6]];
    let e = player_html(&model, &env, &short, &o).unwrap_err();
    assert!(e.to_string().contains("6 values"), "{e}");
    let mut nan = path.clone();
    nan[1][3] = f64::NAN;
    assert!(matches!(
        orthographic_svg(&model, &env, &nan, &o),
        Err(ArmError::BadPath { .. })
    ));
    for bad in [
        DrawOptions {
            poses: 0,
            ..Default::default()
        },
        DrawOptions {
            frames: 1,
            ..Default::default()
        },
        DrawOptions {
            view_px: f64::NAN,
            ..Default::default()
        },
    ] {
        assert!(matches!(
            orthographic_svg(&model, &env, &path, &bad)
                .and_then(|_| player_html(&model, &env, &path, &bad)),
            Err(ArmError::BadOption { .. })
        ));
    }
    let hand = DrawOptions {
        end_effector: Some("no_such_link".into()),
        ..Default::default()
    };
    assert!(matches!(
        orthographic_svg(&model, &env, &path, &hand),
        Err(ArmError::UnknownLink { .. })
    ));
}
