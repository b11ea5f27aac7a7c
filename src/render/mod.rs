//! The 3D renderer, on wgpu: it draws a plain [`Scene`] description into any
//! `wgpu::TextureView`, in a window or off-screen. No UI and no physics here:
//! the scene is built elsewhere (`crate::scene`), and this module only knows
//! spheres, cylinders, lines with a width in pixels, growing trails, a ground
//! with a grid, and text labels.
//!
//! * [`context`]: adapter and device for headless use, an off-screen target, readback.
//! * [`camera`]: cameras and their transforms (`view_from_world`, `clip_from_world`).
//! * [`scene`]: the description types.
//! * `mesh`, `lines`, `ground`, `overlay`: the four pipelines (shaders in `shaders/*.wgsl`).
//!
//! All GPU state lives in one [`Renderer`]. It targets WebGL2-level limits: no
//! storage buffers, no compute, vertex buffer strides under 256 bytes, no base
//! vertex or base instance in draws.
//!
//! **Colour.** Render into an `Rgba8Unorm` texture ([`TARGET_FORMAT`]): the
//! fragment shaders encode sRGB themselves, so the bytes are right both for
//! egui-wgpu (which samples native textures as non-sRGB) and for a PNG. An
//! `*Srgb` target also works; the shaders then leave the encoding to it.
//!
//! **Deterministic mode.** With `sample_count` 1 (no MSAA) and a CPU adapter
//! (lavapipe) a frame is the same bytes on every run; the screenshot tests use it.

pub mod camera;
pub mod context;
mod ground;
pub mod image;
mod lines;
mod mesh;
mod overlay;
pub mod scene;
pub mod video;

pub use camera::{Camera, Orbit, Projection};
pub use context::{
    target_texture, GpuContext, GpuError, HeadlessTarget, ReadRequest, TARGET_FORMAT,
};
pub use image::RgbaImage;
pub use scene::{
    Color, Corner, Cuboid, Cylinder, Ground, Label, LabelPlace, Lighting, LineStyle, Polyline,
    Scene, Shadow, Sphere, Trail, TrailKey, TrailPoint, TrailPoints,
};

use bytemuck::{Pod, Zeroable};

/// The depth buffer's format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

const COMMON_WGSL: &str = include_str!("../../shaders/common.wgsl");

/// A shader module from `body` with `shaders/common.wgsl` before it.
fn shader_module(device: &wgpu::Device, label: &str, body: &str) -> wgpu::ShaderModule {
    let source = [COMMON_WGSL, body].concat();
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// The per-frame uniforms, as `Globals` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct GlobalsUniform {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    forward: [f32; 4],
    light_dir: [f32; 4],
    sky: [f32; 4],
    ground_bounce: [f32; 4],
    background: [f32; 4],
    viewport: [f32; 4],
    flags: [f32; 4],
    light_clip_from_world: [[f32; 4]; 4],
    world_from_clip: [[f32; 4]; 4],
}

/// Side of the sun's shadow map, texels.
pub const SHADOW_MAP_SIZE: u32 = 1024;

/// The sun's orthographic camera for a scene: it looks along −`toward_light`
/// at everything the meshes cover and the ground under them where their
/// shadows fall (so every shadow lands inside the map). World to its clip space.
fn light_clip_from_world(scene: &Scene) -> glam::Mat4 {
    use glam::{Mat4, Vec3};
    let d = scene.lighting.toward_light.normalize_or(Vec3::Z);
    // Where a point's shadow falls on the ground, when the sun is up.
    let ground_z = scene
        .ground
        .as_ref()
        .map(|g| g.center.z)
        .filter(|_| d.z > 0.05);
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let mut add = |p: Vec3| {
        if p.is_finite() {
            lo = lo.min(p);
            hi = hi.max(p);
            if let Some(z) = ground_z {
                let shadow = p - d * ((p.z - z) / d.z);
                lo = lo.min(shadow);
                hi = hi.max(shadow);
            }
        }
    };
    for s in &scene.spheres {
        add(s.center - Vec3::splat(s.radius));
        add(s.center + Vec3::splat(s.radius));
    }
    for c in scene.cylinders.iter().chain(&scene.shadow_casters) {
        add(c.start);
        add(c.end);
    }
    for b in &scene.cuboids {
        let e = b.half_axes[0].abs() + b.half_axes[1].abs() + b.half_axes[2].abs();
        add(b.center - e);
        add(b.center + e);
    }
    if lo.x > hi.x {
        return Mat4::IDENTITY;
    }
    let center = 0.5 * (lo + hi);
    let radius = (0.5 * (hi - lo).length()).max(1e-3) * 1.02;
    let up = if d.z.abs() > 0.99 { Vec3::Y } else { Vec3::Z };
    let view = Mat4::look_at_rh(center + d * (2.0 * radius), center, up);
    let proj = Mat4::orthographic_rh(-radius, radius, -radius, radius, radius, 3.0 * radius);
    proj * view
}

/// What one frame cost in uploads (for tests and benchmarks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameStats {
    /// Trail points written to the GPU this frame.
    pub trail_points_uploaded: usize,
    /// Trail buffers created or rebuilt from scratch this frame.
    pub trail_rebuilds: usize,
    /// Line segments drawn (trails and polylines).
    pub segments_drawn: usize,
}

/// A vertex/uniform buffer that is replaced by a larger one when it must grow.
#[derive(Debug)]
struct GrowBuffer {
    buffer: wgpu::Buffer,
    label: &'static str,
    usage: wgpu::BufferUsages,
}

impl GrowBuffer {
    fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
        size: u64,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        GrowBuffer {
            buffer: Self::create(device, label, usage, size),
            label,
            usage,
        }
    }

    fn create(
        device: &wgpu::Device,
        label: &str,
        usage: wgpu::BufferUsages,
        size: u64,
    ) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size.max(256).next_power_of_two(),
            usage,
            mapped_at_creation: false,
        })
    }

    /// Writes `data` at the start, growing first if needed; true when the buffer was replaced.
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) -> bool {
        let grew = data.len() as u64 > self.buffer.size();
        if grew {
            self.buffer = Self::create(device, self.label, self.usage, data.len() as u64);
        }
        if !data.is_empty() {
            queue.write_buffer(&self.buffer, 0, data);
        }
        grew
    }
}

fn depth_state(write: bool, compare: wgpu::CompareFunction) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    }
}

/// What every pipeline shares: the target's format and sample count, and the
/// layout of bind group 0 (globals + ground).
struct PipelineShared<'a> {
    format: wgpu::TextureFormat,
    sample_count: u32,
    globals_layout: &'a wgpu::BindGroupLayout,
}

impl PipelineShared<'_> {
    fn multisample(&self) -> wgpu::MultisampleState {
        wgpu::MultisampleState {
            count: self.sample_count,
            mask: !0,
            alpha_to_coverage_enabled: false,
        }
    }

    fn color_target(&self, blend: Option<wgpu::BlendState>) -> [Option<wgpu::ColorTargetState>; 1] {
        [Some(wgpu::ColorTargetState {
            format: self.format,
            blend,
            write_mask: wgpu::ColorWrites::ALL,
        })]
    }

    /// A pipeline of the scene: `spec` plus this target's format and samples.
    fn pipeline(&self, device: &wgpu::Device, spec: PipelineSpec<'_>) -> wgpu::RenderPipeline {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(spec.label),
            layout: Some(spec.layout),
            vertex: wgpu::VertexState {
                module: spec.module,
                entry_point: Some(spec.vertex_entry),
                compilation_options: Default::default(),
                buffers: spec.buffers,
            },
            primitive: spec.primitive,
            depth_stencil: Some(spec.depth),
            multisample: self.multisample(),
            fragment: Some(wgpu::FragmentState {
                module: spec.module,
                entry_point: Some(spec.fragment_entry),
                compilation_options: Default::default(),
                targets: &self.color_target(spec.blend),
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    /// A pipeline layout of bind group 0 and then `groups`.
    fn layout(
        &self,
        device: &wgpu::Device,
        label: &str,
        groups: &[&wgpu::BindGroupLayout],
    ) -> wgpu::PipelineLayout {
        let mut layouts = vec![Some(self.globals_layout)];
        layouts.extend(groups.iter().copied().map(Some));
        device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        })
    }
}

/// What differs between the scene's pipelines.
struct PipelineSpec<'a> {
    label: &'a str,
    layout: &'a wgpu::PipelineLayout,
    module: &'a wgpu::ShaderModule,
    vertex_entry: &'a str,
    fragment_entry: &'a str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    primitive: wgpu::PrimitiveState,
    depth: wgpu::DepthStencilState,
    blend: Option<wgpu::BlendState>,
}

/// Multisampled colour (when MSAA is on) and depth textures of the target's size.
#[derive(Debug)]
struct Targets {
    size: [u32; 2],
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

impl Targets {
    fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        sample_count: u32,
        size: [u32; 2],
    ) -> Self {
        let texture = |label, format, sample_count| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size[0],
                        height: size[1],
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        Targets {
            size,
            msaa: (sample_count > 1).then(|| texture("msaa colour", format, sample_count)),
            depth: texture("depth", DEPTH_FORMAT, sample_count),
        }
    }
}

/// All GPU state for drawing scenes: pipelines, buffers, cached trails, and
/// the depth (and MSAA) textures for the current target size.
///
/// Use: create once for a target format (normally [`TARGET_FORMAT`]) and a
/// sample count (4 for MSAA where [`GpuContext::msaa_sample_count`] allows,
/// 1 for deterministic output); then each frame build a [`Scene`] and call
/// [`Renderer::render`] with the encoder, the target view and its size.
pub struct Renderer {
    format: wgpu::TextureFormat,
    sample_count: u32,
    globals: wgpu::Buffer,
    ground_uniform: wgpu::Buffer,
    globals_bind_group: wgpu::BindGroup,
    mesh: mesh::MeshPass,
    /// The sun's shadow map (depth, [`SHADOW_MAP_SIZE`]²) and the bind
    /// group its pass draws with.
    shadow_map: wgpu::TextureView,
    shadow_bind_group: wgpu::BindGroup,
    ground: ground::GroundPass,
    lines: lines::LinePass,
    overlay: overlay::OverlayPass,
    targets: Option<Targets>,
    stats: FrameStats,
}

impl Renderer {
    /// Pipelines for targets of `format`, multisampled `sample_count` times (1 or 4).
    ///
    /// Long: the renderer's GPU objects made in order (layouts, the four
    /// pipelines, the meshes and the shadow map), each part commented; split,
    /// each part would need most of the others' handles.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let sample_count = if sample_count > 1 { 4 } else { 1 };
        let uniform_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[
                uniform_entry(0),
                uniform_entry(1),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        // The shadow pass binds the globals alone (the map is its target).
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow globals"),
            entries: &[uniform_entry(0)],
        });
        let shadow_map = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("shadow map"),
                size: wgpu::Extent3d {
                    width: SHADOW_MAP_SIZE,
                    height: SHADOW_MAP_SIZE,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor::default());
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow comparison"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let uniform = |label, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let globals = uniform("globals", std::mem::size_of::<GlobalsUniform>());
        let ground_uniform = uniform("ground", std::mem::size_of::<ground::GroundUniform>());
        let globals_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: ground_uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&shadow_map),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
            ],
        });
        let shadow_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow globals"),
            layout: &shadow_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let shared = PipelineShared {
            format,
            sample_count,
            globals_layout: &globals_layout,
        };
        Renderer {
            format,
            sample_count,
            globals,
            ground_uniform,
            globals_bind_group,
            mesh: mesh::MeshPass::new(device, &shared, &shadow_layout),
            shadow_map,
            shadow_bind_group,
            ground: ground::GroundPass::new(device, &shared),
            lines: lines::LinePass::new(device, &shared),
            overlay: overlay::OverlayPass::new(device, &shared),
            targets: None,
            stats: FrameStats::default(),
        }
    }

    /// 1 (no MSAA) or 4.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// The target format the pipelines were built for.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Uploads of the last [`Renderer::render`].
    pub fn stats(&self) -> FrameStats {
        self.stats
    }

    /// Records the drawing of `scene` into `target` (a view of a texture of
    /// the renderer's format, `size` pixels, usable as a render attachment).
    /// Buffer uploads go through `queue` and take effect at the next submit;
    /// submit `encoder` after this. (Long: the frame's uploads and passes, in
    /// the order the GPU runs them.)
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: [u32; 2],
        scene: &Scene,
    ) {
        let size = [size[0].max(1), size[1].max(1)];
        if self.targets.as_ref().is_none_or(|t| t.size != size) {
            self.targets = Some(Targets::new(device, self.format, self.sample_count, size));
        }
        let encode_srgb = !self.format.is_srgb();
        queue.write_buffer(
            &self.globals,
            0,
            bytemuck::bytes_of(&self.globals_uniform(scene, size, encode_srgb)),
        );
        queue.write_buffer(
            &self.ground_uniform,
            0,
            bytemuck::bytes_of(&ground::GroundUniform::new(
                scene.ground.as_ref(),
                &scene.lighting,
                scene.background,
                encode_srgb,
            )),
        );
        let mut stats = FrameStats::default();
        let meshes = self.mesh.prepare(device, queue, scene, size);
        let line_draws = self.lines.prepare(device, queue, scene, size, &mut stats);
        let text_scale = scene
            .text_scale
            .unwrap_or_else(|| overlay::default_text_scale(size));
        let rects = self.overlay.prepare(device, queue, scene, size, text_scale);
        self.stats = stats;

        let bg = scene.background;
        let clear = if encode_srgb {
            let e = |c: f32| f64::from(scene::srgb_from_linear(c));
            wgpu::Color {
                r: e(bg.r),
                g: e(bg.g),
                b: e(bg.b),
                a: 1.0,
            }
        } else {
            wgpu::Color {
                r: f64::from(bg.r),
                g: f64::from(bg.g),
                b: f64::from(bg.b),
                a: 1.0,
            }
        };
        let Some(targets) = self.targets.as_ref() else {
            return;
        };
        if scene.ground.is_some() {
            // The sun's view of the meshes, for the shadows on the ground.
            let mut shadow = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow map"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_map,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            shadow.set_bind_group(0, &self.shadow_bind_group, &[]);
            self.mesh.draw_shadow(&mut shadow, meshes);
        }
        let (view, resolve_target, store) = match &targets.msaa {
            Some(msaa) => (msaa, Some(target), wgpu::StoreOp::Discard),
            None => (target, None, wgpu::StoreOp::Store),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.globals_bind_group, &[]);
        if scene.ground.is_some() {
            let perspective = matches!(scene.camera.projection, Projection::Perspective { .. });
            self.ground.draw(&mut pass, perspective);
        }
        self.mesh.draw(&mut pass, meshes);
        self.lines.draw(&mut pass, &line_draws);
        self.overlay.draw(&mut pass, rects);
    }

    /// Renders `scene` into `target` on `device` (the one this renderer was
    /// made on), waits, and returns the pixels.
    pub fn render_to_image(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &HeadlessTarget,
        scene: &Scene,
    ) -> Result<RgbaImage, String> {
        self.render_for_readback(device, queue, target, scene);
        target.read(device)
    }

    /// Renders `scene` into `target` and records its copy into the readback
    /// buffer, without waiting: read it with [`HeadlessTarget::read`], or
    /// ask for it with [`HeadlessTarget::request_read`] and poll
    /// [`HeadlessTarget::take_read`] (a browser, where nothing may block).
    pub fn render_for_readback(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &HeadlessTarget,
        scene: &Scene,
    ) {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("headless frame"),
        });
        self.render(
            device,
            queue,
            &mut encoder,
            &target.view,
            target.size(),
            scene,
        );
        target.copy_to_readback(&mut encoder);
        queue.submit([encoder.finish()]);
    }

    fn globals_uniform(&self, scene: &Scene, size: [u32; 2], encode_srgb: bool) -> GlobalsUniform {
        let cam = &scene.camera;
        let (w, h) = (size[0] as f32, size[1] as f32);
        let perspective = matches!(cam.projection, Projection::Perspective { .. });
        let l = &scene.lighting;
        let rgb = |c: Color| [c.r, c.g, c.b, c.a];
        GlobalsUniform {
            clip_from_world: cam.clip_from_world(w / h).to_cols_array_2d(),
            eye: cam
                .eye
                .extend(if perspective { 1.0 } else { 0.0 })
                .to_array(),
            forward: cam.forward().extend(0.0).to_array(),
            light_dir: l
                .toward_light
                .normalize_or(glam::Vec3::Z)
                .extend(l.intensity)
                .to_array(),
            sky: rgb(l.sky),
            ground_bounce: rgb(l.ground_bounce),
            background: rgb(scene.background),
            viewport: [w, h, 1.0 / w, 1.0 / h],
            flags: [
                if encode_srgb { 1.0 } else { 0.0 },
                if scene.ground.is_some() { 1.0 } else { 0.0 },
                // Fog over a few times the ground's size (none without a ground).
                scene.ground.as_ref().map_or(0.0, |g| 3.0 * g.half_extent),
                0.0,
            ],
            light_clip_from_world: light_clip_from_world(scene).to_cols_array_2d(),
            world_from_clip: cam.clip_from_world(w / h).inverse().to_cols_array_2d(),
        }
    }
}
