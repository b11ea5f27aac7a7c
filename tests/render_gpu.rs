//! The renderer on a real adapter, through the library: trails grow by
//! appending, the colours are right, and the picture does not depend on how
//! the trail got to the GPU. Without a graphics adapter these tests fail with
//! the message saying what to install (a skipped test is not a passing one).

use slewsway::choices::View;
use slewsway::physics::{ModelKind, Models, Params, Sample};
use slewsway::render::{
    Color, GpuContext, HeadlessTarget, Renderer, RgbaImage, Scene, TARGET_FORMAT,
};
use slewsway::scene::{self, PayloadTrail, SceneOptions};
use slewsway::sim::{self, TimeGrid};

const SIZE: [u32; 2] = [320, 180];

fn gpu() -> GpuContext {
    std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    match GpuContext::headless() {
        Ok(ctx) => ctx,
        Err(e) => panic!("these tests need a graphics adapter: {e}"),
    }
}

fn samples(duration: f64) -> Vec<Sample> {
    let grid = TimeGrid::new(duration, 0.01).expect("test setup");
    sim::run(ModelKind::Exact, &Params::paper(), &grid).expect("test setup")
}

fn options(tracks: &[PayloadTrail], t: f64) -> SceneOptions {
    SceneOptions {
        rig: scene::default_rig(View::Top, &Params::paper(), t, tracks, SIZE, 10.0),
        size: SIZE,
        absolute_paths: true,
        relative_paths: true,
        exaggeration: 10.0,
        labels: true,
        zone: None,
        crane: slewsway::choices::CraneModel::Auto,
        payload_size: None,
        annotate: false,
    }
}

fn frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    target: &HeadlessTarget,
    tracks: &[PayloadTrail],
    t: f64,
    rig: &SceneOptions,
) -> RgbaImage {
    let scene = scene::build_scene(&Params::paper(), t, tracks, rig);
    renderer
        .render_to_image(&ctx.device, &ctx.queue, target, &scene)
        .expect("test setup")
}

#[test]
fn trails_upload_only_their_new_points() {
    let ctx = gpu();
    let target = HeadlessTarget::new(&ctx.device, SIZE);
    let mut renderer = Renderer::new(&ctx.device, TARGET_FORMAT, 1);
    let all = samples(12.0);
    let mut track = PayloadTrail::new(ModelKind::Exact, Models::Exact);
    for s in &all[..500] {
        track.push(s);
    }
    // One camera for every frame, so that only the trails change.
    let rig = options(std::slice::from_ref(&track), 12.0);

    frame(
        &ctx,
        &mut renderer,
        &target,
        std::slice::from_ref(&track),
        all[499].t,
        &rig,
    );
    let first = renderer.stats();
    assert_eq!(
        first.trail_rebuilds, 2,
        "absolute and relative path: {first:?}"
    );
    assert_eq!(first.trail_points_uploaded, 1000, "{first:?}");

    for s in &all[500..510] {
        track.push(s);
    }
    frame(
        &ctx,
        &mut renderer,
        &target,
        std::slice::from_ref(&track),
        all[509].t,
        &rig,
    );
    let append = renderer.stats();
    assert_eq!(append.trail_rebuilds, 0, "{append:?}");
    assert_eq!(
        append.trail_points_uploaded, 20,
        "10 new points in each path: {append:?}"
    );

    // Grown well past the first buffer's capacity (1024): rebuilt once, then appending again.
    for s in &all[510..1100] {
        track.push(s);
    }
    frame(
        &ctx,
        &mut renderer,
        &target,
        std::slice::from_ref(&track),
        all[1099].t,
        &rig,
    );
    assert_eq!(renderer.stats().trail_rebuilds, 2);
    for s in &all[1100..1200] {
        track.push(s);
    }
    let grown = frame(
        &ctx,
        &mut renderer,
        &target,
        std::slice::from_ref(&track),
        all[1199].t,
        &rig,
    );
    assert_eq!(renderer.stats().trail_rebuilds, 0);
    assert_eq!(renderer.stats().trail_points_uploaded, 200);

    // Nothing new: nothing uploaded.
    frame(
        &ctx,
        &mut renderer,
        &target,
        std::slice::from_ref(&track),
        all[1199].t,
        &rig,
    );
    assert_eq!(renderer.stats().trail_points_uploaded, 0);

    // The picture is the same as from a renderer that uploads it all at once.
    let mut fresh = Renderer::new(&ctx.device, TARGET_FORMAT, 1);
    let whole = frame(
        &ctx,
        &mut fresh,
        &target,
        std::slice::from_ref(&track),
        all[1199].t,
        &rig,
    );
    assert!(
        grown == whole,
        "appended and whole uploads draw different pictures"
    );

    // A reset starts new buffers.
    track.clear();
    for s in &all[..5] {
        track.push(s);
    }
    frame(
        &ctx,
        &mut renderer,
        &target,
        std::slice::from_ref(&track),
        all[4].t,
        &rig,
    );
    assert_eq!(renderer.stats().trail_rebuilds, 2);
    assert_eq!(renderer.stats().trail_points_uploaded, 10);
}

#[test]
fn background_is_written_as_srgb_bytes() {
    // The target is Rgba8Unorm and the shaders encode sRGB: a colour given as
    // sRGB #e6ebf0 must come back as exactly those bytes (not darker, not lighter).
    let ctx = gpu();
    let target = HeadlessTarget::new(&ctx.device, SIZE);
    let mut renderer = Renderer::new(&ctx.device, TARGET_FORMAT, 1);
    let tracks: [PayloadTrail; 0] = [];
    let rig = options(&tracks, 0.0);
    let background = Color::srgb(0xe6, 0xeb, 0xf0);
    let scene = Scene::empty(
        scene::build_scene(&Params::paper(), 0.0, &tracks, &rig).camera,
        background,
    );
    let image = renderer
        .render_to_image(&ctx.device, &ctx.queue, &target, &scene)
        .unwrap();
    for (x, y) in [
        (0, 0),
        (SIZE[0] - 1, SIZE[1] - 1),
        (SIZE[0] / 2, SIZE[1] / 3),
    ] {
        assert_eq!(
            image.pixel(x, y),
            [0xe6, 0xeb, 0xf0, 0xff],
            "pixel ({x}, {y})"
        );
    }
}

#[test]
fn msaa_frame_has_the_same_layout_as_the_deterministic_one() {
    // Anti-aliasing changes edges only: the two frames agree almost everywhere.
    let ctx = gpu();
    let samples_per_pixel = ctx.msaa_sample_count(TARGET_FORMAT);
    let target = HeadlessTarget::new(&ctx.device, SIZE);
    let all = samples(15.0);
    let mut track = PayloadTrail::new(ModelKind::Exact, Models::Exact);
    for s in &all {
        track.push(s);
    }
    let tracks = [track];
    let rig = options(&tracks, 15.0);
    let mut plain = Renderer::new(&ctx.device, TARGET_FORMAT, 1);
    let mut smooth = Renderer::new(&ctx.device, TARGET_FORMAT, samples_per_pixel);
    let a = frame(&ctx, &mut plain, &target, &tracks, 15.0, &rig);
    let b = frame(&ctx, &mut smooth, &target, &tracks, 15.0, &rig);
    let far = a
        .rgba
        .chunks_exact(4)
        .zip(b.rgba.chunks_exact(4))
        .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > 40))
        .count();
    let total = (SIZE[0] * SIZE[1]) as usize;
    assert!(
        far < total / 20,
        "{far} of {total} pixels differ a lot with MSAA {samples_per_pixel}×"
    );
    if samples_per_pixel > 1 {
        // …and it does change the edges.
        assert!(a != b, "MSAA {samples_per_pixel}× changed nothing");
    }
}
