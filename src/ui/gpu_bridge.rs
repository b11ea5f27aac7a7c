//! The one bridge between egui and the renderer, in the manner of rerun's
//! `re_renderer` callback: the [`Renderer`] and the 3D view's texture live in
//! egui-wgpu's callback resources (created once per render state by
//! [`install`]); each frame the viewport hands egui a paint callback whose
//! `prepare` renders the frame's [`Scene`] into that texture and returns its
//! command buffer to egui, which submits it before its own pass, where the
//! texture is drawn as an image. PNG export ([`render_image`]) renders with
//! the same renderer, off-screen.
//!
//! Nothing else in the app touches wgpu; the renderer knows nothing of egui.

use crate::render::{
    target_texture, HeadlessTarget, Renderer, RgbaImage, Scene, DEPTH_FORMAT, TARGET_FORMAT,
};

/// What lives in egui-wgpu's callback resources.
struct ViewResources {
    renderer: Renderer,
    target: Option<Target>,
}

/// The 3D view's texture, registered with egui.
struct Target {
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: [u32; 2],
    id: egui::TextureId,
}

/// Puts the renderer into the callback resources of `rs` (once; later calls
/// keep it): 4× MSAA when `msaa` and the adapter allows, else none.
pub fn install(rs: &egui_wgpu::RenderState, msaa: bool) {
    let mut egui_renderer = rs.renderer.write();
    if egui_renderer.callback_resources.contains::<ViewResources>() {
        return;
    }
    let ok = |f| {
        rs.adapter
            .get_texture_format_features(f)
            .flags
            .sample_count_supported(4)
    };
    let samples = if msaa && ok(TARGET_FORMAT) && ok(DEPTH_FORMAT) {
        4
    } else {
        1
    };
    egui_renderer.callback_resources.insert(ViewResources {
        renderer: Renderer::new(&rs.device, TARGET_FORMAT, samples),
        target: None,
    });
}

/// The view's texture at `size` px (made or resized first), for egui to draw.
/// `None` when [`install`] has not been called.
pub fn view_texture(rs: &egui_wgpu::RenderState, size: [u32; 2]) -> Option<egui::TextureId> {
    let size = [size[0].max(1), size[1].max(1)];
    let mut guard = rs.renderer.write();
    let egui_renderer = &mut *guard;
    let res = egui_renderer
        .callback_resources
        .get_mut::<ViewResources>()?;
    if let Some(t) = res.target.as_ref().filter(|t| t.size == size) {
        return Some(t.id);
    }
    let (texture, view) = target_texture(
        &rs.device,
        "viewport",
        size,
        wgpu::TextureUsages::TEXTURE_BINDING,
    );
    let id = match res.target.take() {
        Some(old) => {
            egui_renderer.update_egui_texture_from_wgpu_texture(
                &rs.device,
                &view,
                wgpu::FilterMode::Linear,
                old.id,
            );
            old.id
        }
        None => egui_renderer.register_native_texture(&rs.device, &view, wgpu::FilterMode::Linear),
    };
    // Taken again: registering needed the egui renderer itself.
    let res = egui_renderer
        .callback_resources
        .get_mut::<ViewResources>()?;
    res.target = Some(Target {
        _texture: texture,
        view,
        size,
        id,
    });
    Some(id)
}

/// Size of the view's texture, px (`None` before the first frame).
pub fn texture_size(rs: &egui_wgpu::RenderState) -> Option<[u32; 2]> {
    let r = rs.renderer.read();
    let res = r.callback_resources.get::<ViewResources>()?;
    res.target.as_ref().map(|t| t.size)
}

/// A paint callback that renders `scene` into the view's texture before
/// egui draws it; add it to the painter before the texture's image.
pub fn paint_callback(rect: egui::Rect, scene: Scene) -> egui::PaintCallback {
    egui_wgpu::Callback::new_paint_callback(rect, RenderView { scene })
}

/// One frame of the 3D view, as egui-wgpu's callback.
struct RenderView {
    scene: Scene,
}

impl egui_wgpu::CallbackTrait for RenderView {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = resources.get_mut::<ViewResources>() else {
            return Vec::new();
        };
        let Some(target) = &res.target else {
            return Vec::new();
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("viewport"),
        });
        res.renderer.render(
            device,
            queue,
            &mut encoder,
            &target.view,
            target.size,
            &self.scene,
        );
        vec![encoder.finish()]
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        _render_pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        // egui draws the texture `prepare` rendered into, as an image.
    }
}

/// Renders `scene` off-screen at `size` px with the view's renderer and
/// returns the pixels (PNG export).
pub fn render_image(
    rs: &egui_wgpu::RenderState,
    scene: &Scene,
    size: [u32; 2],
) -> Result<RgbaImage, String> {
    let pending = start_image(rs, scene, size)?;
    pending.target.read(&rs.device)
}

/// An image being rendered off-screen and read back ([`start_image`]).
pub struct PendingImage {
    target: HeadlessTarget,
    request: Option<crate::render::ReadRequest>,
}

impl PendingImage {
    /// The pixels, once the GPU has handed them back (`None` until then;
    /// in a browser that is a frame or more later).
    pub fn poll(&mut self, rs: &egui_wgpu::RenderState) -> Option<Result<RgbaImage, String>> {
        let request = self
            .request
            .get_or_insert_with(|| self.target.request_read());
        self.target.take_read(&rs.device, request)
    }
}

/// Renders `scene` at `size` off-screen with the view's renderer and asks
/// for its pixels without waiting for them ([`PendingImage::poll`]).
pub fn start_image(
    rs: &egui_wgpu::RenderState,
    scene: &Scene,
    size: [u32; 2],
) -> Result<PendingImage, String> {
    let max = rs.device.limits().max_texture_dimension_2d;
    if size[0] > max || size[1] > max {
        return Err(format!(
            "{}×{} px is more than this GPU allows ({max} px a side)",
            size[0], size[1]
        ));
    }
    let mut egui_renderer = rs.renderer.write();
    let res = egui_renderer
        .callback_resources
        .get_mut::<ViewResources>()
        .ok_or("the 3D view has no renderer")?;
    let target = HeadlessTarget::new(&rs.device, size);
    res.renderer
        .render_for_readback(&rs.device, &rs.queue, &target, scene);
    Ok(PendingImage {
        target,
        request: None,
    })
}
