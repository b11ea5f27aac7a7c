//! Every camera's default framing keeps the payload in the picture at every
//! time and aspect ratio: the camera is fitted at the start of the run (as
//! the app fits it on its first frame) and the payload's projected position
//! is checked at late times too, on the lab crane and the tower crane, in
//! landscape, square and portrait images. (The top view once framed only
//! the first quadrant: the boom left the picture past 100°.)

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use slewsway::choices::{CraneModel, View};
use slewsway::physics::Models;
use slewsway::scene::{self, SceneOptions, Trails};
use slewsway::sim::history::History;

fn params(preset: &str) -> slewsway::physics::Params {
    slewsway::scenario::preset(preset)
        .unwrap()
        .params(preset)
        .unwrap()
}

#[test]
fn every_view_keeps_the_payload_in_the_picture() {
    let sizes = [[1280, 720], [720, 720], [480, 800]];
    let times = [0.0, 4.28, 15.0, 22.0, 40.0, 90.0];
    let mut failures = Vec::new();
    for preset in ["paper", "stop-at-180", "tower-crane", "task-long-cable"] {
        let p = params(preset);
        let mut h = History::with_max_duration(&p, 90.0).unwrap();
        h.extend_to(90.0, usize::MAX);
        for view in View::ALL {
            for size in sizes {
                let aspect = size[0] as f32 / size[1] as f32;
                let mut tracks = Trails::new(&h, 1);
                tracks.sync(&h, &[], &h.snapshot(0.0), 30.0);
                let rig = scene::default_rig(view, &p, 0.0, tracks.all(), size, 1.0);
                for t in times {
                    tracks.sync(&h, &[], &h.snapshot(t), 30.0);
                    let shown = tracks.shown(Models::Exact);
                    let options = SceneOptions {
                        rig,
                        size,
                        absolute_paths: true,
                        relative_paths: false,
                        exaggeration: 1.0,
                        labels: true,
                        zone: None,
                        crane: CraneModel::Auto,
                        payload_size: None,
                        annotate: false,
                    };
                    let s = scene::build_scene(&p, t, &shown, &options);
                    let payload = shown[0].latest().unwrap().payload_in_world.as_vec3();
                    let clip = s.camera.clip_from_world(aspect) * payload.extend(1.0);
                    let ndc = clip.truncate() / clip.w;
                    let inside = clip.w > 0.0 && ndc.x.abs() <= 0.98 && ndc.y.abs() <= 0.98;
                    if !inside {
                        failures.push(format!(
                            "{preset}, {} view, {}×{}, t = {t}: the payload is at ({:.2}, {:.2}), w = {:.3}",
                            view.name(),
                            size[0],
                            size[1],
                            ndc.x,
                            ndc.y,
                            clip.w
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
