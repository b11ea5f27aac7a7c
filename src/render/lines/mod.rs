//! Lines with a width in pixels (`shaders/line.wgsl`): the scene's small
//! polylines, re-uploaded every frame, and its trails, which stay on the GPU
//! and grow by appending (see [`super::Trail`] for the contract).

use super::scene::{LineStyle, Scene, TrailKey, TrailPoint};
use super::{depth_state, shader_module, FrameStats, GrowBuffer, PipelineShared, PipelineSpec};
use bytemuck::{Pod, Zeroable};
use glam::Mat4;
use std::collections::HashMap;
use wgpu::util::DeviceExt;

mod plan;
use plan::{
    draw_ranges, lengths, plan_upload, screen_stride, TrailState, TrailUpload, HIDDEN_POINTS,
    OLDER_SEGMENT_BUDGET, RECENT_POINTS,
};

/// Per-draw uniforms, as `LineParams` in `shaders/line.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct LineParams {
    world_from_local: [[f32; 4]; 4],
    color: [f32; 4],
    style: [f32; 4],
    range: [u32; 4],
}

/// Points per row of a point texture (two RGBA32F texels each: 2048 texels, WebGL2's least limit).
const POINTS_PER_ROW: usize = 1024;
const ROW_TEXELS: u32 = 2 * POINTS_PER_ROW as u32;
const TEXEL_BYTES: usize = 16;

/// The most points of one trail the GPU keeps (2048 rows); a longer trail
/// shows its newest points only.
pub const MAX_TRAIL_POINTS: usize = 2048 * POINTS_PER_ROW;

/// A texture of points, two RGBA32F texels per point (anchor, offset).
struct PointTexture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    rows: u32,
}

impl PointTexture {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, points: usize) -> Self {
        let max_rows = device.limits().max_texture_dimension_2d.min(2048);
        let rows = (points.div_ceil(POINTS_PER_ROW).max(1) as u32)
            .next_power_of_two()
            .min(max_rows);
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("line points"),
            size: wgpu::Extent3d {
                width: ROW_TEXELS,
                height: rows,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("line points"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&view),
            }],
        });
        PointTexture {
            texture,
            bind_group,
            rows,
        }
    }

    fn capacity(&self) -> usize {
        self.rows as usize * POINTS_PER_ROW
    }

    /// Writes `points` as points `first..` (row by row: at most three writes).
    fn write(&self, queue: &wgpu::Queue, first: usize, points: &[TrailPoint]) {
        let n = points.len().min(self.capacity().saturating_sub(first));
        let mut done = 0;
        while done < n {
            let i = first + done;
            let (row, col) = (i / POINTS_PER_ROW, i % POINTS_PER_ROW);
            let count = if col == 0 && n - done >= POINTS_PER_ROW {
                // Whole rows at once.
                (n - done) / POINTS_PER_ROW * POINTS_PER_ROW
            } else {
                // The rest of this row.
                (POINTS_PER_ROW - col).min(n - done)
            };
            let (width, height) = if count > POINTS_PER_ROW {
                (ROW_TEXELS, (count / POINTS_PER_ROW) as u32)
            } else {
                (2 * count as u32, 1)
            };
            let texels: Vec<[f32; 4]> = points[done..done + count]
                .iter()
                .flat_map(|p| {
                    [
                        [p.anchor[0], p.anchor[1], p.anchor[2], 0.0],
                        [p.offset[0], p.offset[1], p.offset[2], 0.0],
                    ]
                })
                .collect();
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: 2 * col as u32,
                        y: row as u32,
                        z: 0,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&texels),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(width * TEXEL_BYTES as u32),
                    rows_per_image: Some(height),
                },
                wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
            );
            done += count;
        }
    }
}

struct GpuTrail {
    state: TrailState,
    points: PointTexture,
}

/// Where one draw's points are.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// The per-frame polyline texture.
    Polylines,
    Trail(TrailKey),
}

/// Which passes draw it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Passes {
    Both,
    VisibleOnly,
    HiddenOnly,
    /// Only as 1-px lines (the older history of a long trail).
    Thin,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct LineDraw {
    source: Source,
    segments: u32,
    /// Byte offset of its `LineParams` in the uniform buffer.
    params_offset: u32,
    passes: Passes,
    opaque: bool,
}

pub(super) struct LinePass {
    /// Depth-tested lines, opaque and translucent.
    visible_opaque: wgpu::RenderPipeline,
    visible_blended: wgpu::RenderPipeline,
    /// The older part of long trails, 1 px.
    thin: wgpu::RenderPipeline,
    /// Then the parts of them behind something, faint.
    hidden: wgpu::RenderPipeline,
    params_layout: wgpu::BindGroupLayout,
    points_layout: wgpu::BindGroupLayout,
    params: GrowBuffer,
    params_bind_group: wgpu::BindGroup,
    params_stride: usize,
    polylines: PointTexture,
    trails: HashMap<TrailKey, GpuTrail>,
    /// 4s + (0, 1, 2, 2, 1, 3) for every segment s a draw may have.
    quad_indices: wgpu::Buffer,
    quad_capacity: usize,
}

impl LinePass {
    /// The pass's pipeline, layouts and buffers. (Long: wgpu's descriptors one
    /// after another, with nothing to name in between.)
    pub(super) fn new(device: &wgpu::Device, shared: &PipelineShared<'_>) -> Self {
        let module = shader_module(
            device,
            "line.wgsl",
            include_str!("../../../shaders/line.wgsl"),
        );
        let params_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("line params"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<LineParams>() as u64
                    ),
                },
                count: None,
            }],
        });
        let points_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("line points"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let layout = shared.layout(device, "lines", &[&params_layout, &points_layout]);
        let pipeline =
            |label, depth: wgpu::DepthStencilState, fragment_entry, blend, thin: bool| {
                shared.pipeline(
                    device,
                    PipelineSpec {
                        label,
                        layout: &layout,
                        module: &module,
                        vertex_entry: if thin { "vs_thin" } else { "vs_main" },
                        fragment_entry,
                        buffers: &[],
                        primitive: wgpu::PrimitiveState {
                            topology: if thin {
                                wgpu::PrimitiveTopology::LineStrip
                            } else {
                                wgpu::PrimitiveTopology::TriangleList
                            },
                            ..Default::default()
                        },
                        depth,
                        blend,
                    },
                )
            };
        // Lines test depth against the meshes but write none: the hidden pass
        // then finds exactly the parts behind a mesh, and a software rasteriser
        // draws them faster. Opaque lines skip blending for the same reason.
        let blend = Some(wgpu::BlendState::ALPHA_BLENDING);
        let visible_opaque = pipeline(
            "lines",
            depth_state(false, wgpu::CompareFunction::LessEqual),
            "fs_main",
            None,
            false,
        );
        let thin = pipeline(
            "lines, thin history",
            depth_state(false, wgpu::CompareFunction::LessEqual),
            "fs_main",
            None,
            true,
        );
        let visible_blended = pipeline(
            "lines, translucent",
            depth_state(false, wgpu::CompareFunction::LessEqual),
            "fs_main",
            blend,
            false,
        );
        let hidden = pipeline(
            "lines, hidden parts",
            depth_state(false, wgpu::CompareFunction::Greater),
            "fs_hidden",
            blend,
            false,
        );
        let align = device.limits().min_uniform_buffer_offset_alignment as usize;
        let params_stride = std::mem::size_of::<LineParams>().div_ceil(align) * align;
        let params = GrowBuffer::new(
            device,
            "line params",
            wgpu::BufferUsages::UNIFORM,
            16 * params_stride as u64,
        );
        let params_bind_group = Self::params_bind_group(device, &params_layout, &params.buffer);
        let polylines = PointTexture::new(device, &points_layout, POINTS_PER_ROW);
        let quad_capacity = RECENT_POINTS.max(OLDER_SEGMENT_BUDGET);
        let quad_indices = Self::quad_indices(device, quad_capacity);
        LinePass {
            visible_opaque,
            visible_blended,
            thin,
            hidden,
            params_layout,
            points_layout,
            params,
            params_bind_group,
            params_stride,
            polylines,
            trails: HashMap::new(),
            quad_indices,
            quad_capacity,
        }
    }

    fn quad_indices(device: &wgpu::Device, segments: usize) -> wgpu::Buffer {
        let indices: Vec<u32> = (0..segments as u32)
            .flat_map(|s| [0, 1, 2, 2, 1, 3].map(|c| 4 * s + c))
            .collect();
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("line quads"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        })
    }

    fn params_bind_group(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        buffer: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("line params"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<LineParams>() as u64),
                }),
            }],
        })
    }

    /// Uploads the polylines, brings the trails' textures up to date (only
    /// their new points, normally), drops the textures of trails no longer in
    /// the scene, and writes one `LineParams` per draw. (Long: one pass over
    /// the scene's lines whose steps share the draw list being built.)
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        size: [u32; 2],
        stats: &mut FrameStats,
    ) -> Vec<LineDraw> {
        let metres_per_pixel = scene.camera.metres_per_pixel(size[1], scene.camera.target);
        let mut draws = Vec::new();
        let mut params: Vec<u8> = Vec::new();
        let stride = self.params_stride;
        let mut push =
            |p: LineParams, source, segments: usize, passes, draws: &mut Vec<LineDraw>| {
                let opaque = p.color[3] >= 1.0;
                let offset = params.len();
                params.extend_from_slice(bytemuck::bytes_of(&p));
                params.resize(offset + stride, 0);
                draws.push(LineDraw {
                    source,
                    segments: segments as u32,
                    params_offset: offset as u32,
                    passes,
                    opaque,
                });
            };

        // Polylines: every frame, into one texture; non-finite points end a piece.
        let mut points: Vec<TrailPoint> = Vec::new();
        for line in &scene.polylines {
            for piece in line.points.split(|p| !p.is_finite()) {
                if piece.len() < 2 {
                    continue;
                }
                let first = points.len();
                points.extend(piece.iter().map(|p| TrailPoint {
                    anchor: p.to_array(),
                    offset: [0.0; 3],
                }));
                let segments = piece.len() - 1;
                let last = first + segments;
                let p = LineParams::new(Mat4::IDENTITY, 0.0, &line.style, (first, 1, last, first));
                push(p, Source::Polylines, segments, Passes::Both, &mut draws);
            }
        }
        points.truncate(MAX_TRAIL_POINTS);
        if points.len() > self.polylines.capacity() {
            self.polylines = PointTexture::new(device, &self.points_layout, points.len());
        }
        self.polylines.write(queue, 0, &points);

        // Trails: append what is new.
        let mut seen = Vec::with_capacity(scene.trails.len());
        for trail in &scene.trails {
            let newest = &trail.points[trail.points.len().saturating_sub(MAX_TRAIL_POINTS)..];
            self.update_trail(device, queue, trail.key, trail.generation, newest, stats);
            seen.push(trail.key);
            if !trail.displacement_scale.is_finite() {
                continue;
            }
            let last = newest.len().saturating_sub(1);
            let params = |first, step| {
                LineParams::new(
                    trail.world_from_local,
                    trail.displacement_scale,
                    &trail.style,
                    (first, step, last, 0),
                )
            };
            let source = Source::Trail(trail.key);
            let min_stride = self.trails.get(&trail.key).map_or(1, |t| {
                let m = trail.world_from_local;
                let scale = m
                    .x_axis
                    .truncate()
                    .length()
                    .max(m.y_axis.truncate().length())
                    .max(m.z_axis.truncate().length());
                let length = scale as f64
                    * (t.state.anchor_length
                        + f64::from(trail.displacement_scale.abs()) * t.state.offset_length);
                screen_stride(newest.len(), length as f32, metres_per_pixel)
            });
            let ranges = draw_ranges(newest.len(), min_stride);
            let s = min_stride.max(1).next_power_of_two();
            let whole = ranges.len() == 1 && last <= HIDDEN_POINTS * s;
            for (k, &(first, step, segments)) in ranges.iter().enumerate() {
                let passes = if whole {
                    Passes::Both
                } else if k + 1 < ranges.len() {
                    Passes::Thin
                } else {
                    Passes::VisibleOnly
                };
                push(params(first, step), source, segments, passes, &mut draws);
            }
            if !whole && last > 0 {
                let first = last.saturating_sub(HIDDEN_POINTS * s) / s * s;
                let segments = (last - first).div_ceil(s);
                push(
                    params(first, s),
                    source,
                    segments,
                    Passes::HiddenOnly,
                    &mut draws,
                );
            }
        }
        self.trails.retain(|k, _| seen.contains(k));

        let most = draws.iter().map(|d| d.segments as usize).max().unwrap_or(0);
        if most > self.quad_capacity {
            self.quad_capacity = most.next_power_of_two();
            self.quad_indices = Self::quad_indices(device, self.quad_capacity);
        }
        if self.params.write(device, queue, &params) {
            self.params_bind_group =
                Self::params_bind_group(device, &self.params_layout, &self.params.buffer);
        }
        stats.segments_drawn = draws
            .iter()
            .filter(|d| d.passes != Passes::HiddenOnly)
            .map(|d| d.segments as usize)
            .sum();
        draws
    }

    fn update_trail(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        key: TrailKey,
        generation: u64,
        points: &[TrailPoint],
        stats: &mut FrameStats,
    ) {
        let cached = self.trails.get(&key);
        match plan_upload(cached.map(|t| &t.state), generation, points) {
            TrailUpload::Nothing => {}
            TrailUpload::Rebuild => {
                let texture = PointTexture::new(device, &self.points_layout, points.len());
                texture.write(queue, 0, points);
                let (anchor_length, offset_length) = lengths(None, points);
                let state = TrailState {
                    generation,
                    uploaded: points.len(),
                    last: points.last().copied(),
                    capacity: texture.capacity(),
                    anchor_length,
                    offset_length,
                };
                self.trails.insert(
                    key,
                    GpuTrail {
                        state,
                        points: texture,
                    },
                );
                stats.trail_rebuilds += 1;
                stats.trail_points_uploaded += points.len();
            }
            TrailUpload::Tail { from } => {
                if let Some(t) = self.trails.get_mut(&key) {
                    let tail = &points[from..];
                    t.points.write(queue, from, tail);
                    let (la, lo) = lengths(t.state.last, tail);
                    t.state.anchor_length += la;
                    t.state.offset_length += lo;
                    t.state.uploaded = points.len();
                    t.state.last = points.last().copied();
                    stats.trail_points_uploaded += tail.len();
                }
            }
        }
    }

    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, draws: &[LineDraw]) {
        if draws.is_empty() {
            return;
        }
        pass.set_index_buffer(self.quad_indices.slice(..), wgpu::IndexFormat::Uint32);
        // The faint history first, then the lines, then what they hide, faintly.
        type Selects = fn(&LineDraw) -> bool;
        let passes: [(&wgpu::RenderPipeline, Selects); 4] = [
            (&self.thin, |d| d.passes == Passes::Thin),
            (&self.visible_opaque, |d| {
                matches!(d.passes, Passes::Both | Passes::VisibleOnly) && d.opaque
            }),
            (&self.visible_blended, |d| {
                matches!(d.passes, Passes::Both | Passes::VisibleOnly) && !d.opaque
            }),
            (&self.hidden, |d| {
                matches!(d.passes, Passes::Both | Passes::HiddenOnly)
            }),
        ];
        for (pipeline, selected) in passes {
            let mut set = false;
            for d in draws.iter().filter(|d| selected(d)) {
                let points = match d.source {
                    Source::Polylines => &self.polylines,
                    Source::Trail(key) => match self.trails.get(&key) {
                        Some(t) => &t.points,
                        None => continue,
                    },
                };
                if !set {
                    pass.set_pipeline(pipeline);
                    set = true;
                }
                pass.set_bind_group(1, &self.params_bind_group, &[d.params_offset]);
                pass.set_bind_group(2, &points.bind_group, &[]);
                if d.passes == Passes::Thin {
                    pass.draw(0..d.segments + 1, 0..1);
                } else {
                    pass.draw_indexed(0..6 * d.segments, 0, 0..1);
                }
            }
        }
    }
}

impl LineParams {
    /// `range` = (first point of the draw, stride, last point of the line,
    /// first point of the line).
    fn new(
        world_from_local: Mat4,
        displacement_scale: f32,
        style: &LineStyle,
        range: (usize, usize, usize, usize),
    ) -> Self {
        LineParams {
            world_from_local: world_from_local.to_cols_array_2d(),
            color: style.color.to_array(),
            style: [
                style.width_px.max(0.0),
                displacement_scale,
                style.fade_to.clamp(0.0, 1.0),
                0.0,
            ],
            range: [
                range.0 as u32,
                range.1 as u32,
                range.2 as u32,
                range.3 as u32,
            ],
        }
    }
}
