//! Lines with a width in pixels (`shaders/line.wgsl`): the scene's small
//! polylines, re-uploaded every frame, and its trails, which stay on the GPU
//! and grow by appending (see [`super::Trail`] for the contract).

use super::scene::{LineStyle, Scene, TrailKey, TrailPoint};
use super::{depth_state, shader_module, FrameStats, GrowBuffer, PipelineShared, PipelineSpec};
use bytemuck::{Pod, Zeroable};
use glam::Mat4;
use std::collections::HashMap;
use wgpu::util::DeviceExt;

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

/// The newest points of a trail always drawn one by one; older ones may be
/// drawn with a stride (see [`draw_ranges`]).
const RECENT_POINTS: usize = 1024;
/// Most segments drawn for the older part of a trail.
const OLDER_SEGMENT_BUDGET: usize = 1024;
/// The newest points of a trail whose hidden parts (inside the payload,
/// behind the mast) are drawn faintly; the older, faded history is not.
const HIDDEN_POINTS: usize = 256;

/// What the renderer remembers of a trail it has uploaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TrailState {
    generation: u64,
    /// Points in the texture.
    uploaded: usize,
    /// The last of them, to check the prefix is still the one uploaded.
    last: Option<TrailPoint>,
    /// Points the texture holds.
    capacity: usize,
    /// Sums of the distances between consecutive anchors and between
    /// consecutive offsets (local units): the drawn length is at most
    /// anchor_length + scale · offset_length.
    anchor_length: f64,
    offset_length: f64,
}

/// The two sums of [`TrailState`] over `points`, from the point before them (if any).
fn lengths(before: Option<TrailPoint>, points: &[TrailPoint]) -> (f64, f64) {
    let dist = |a: [f32; 3], b: [f32; 3]| {
        glam::Vec3::from_array(a)
            .as_dvec3()
            .distance(glam::Vec3::from_array(b).as_dvec3())
    };
    let mut prev = before;
    let (mut la, mut lo) = (0.0, 0.0);
    for p in points {
        if let Some(q) = prev {
            la += dist(q.anchor, p.anchor);
            lo += dist(q.offset, p.offset);
        }
        prev = Some(*p);
    }
    (la, lo)
}

/// What to send to the GPU for a trail this frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TrailUpload {
    /// The texture already holds every point.
    Nothing,
    /// Append the points from this index on.
    Tail { from: usize },
    /// Make a new texture (first sight, reset, shrink, changed prefix, or full) and upload all.
    Rebuild,
}

/// Decides how to bring the GPU copy of `points` up to date.
pub(super) fn plan_upload(
    cached: Option<&TrailState>,
    generation: u64,
    points: &[TrailPoint],
) -> TrailUpload {
    let Some(c) = cached else {
        return TrailUpload::Rebuild;
    };
    let prefix_kept = c.generation == generation
        && points.len() >= c.uploaded
        && (c.uploaded == 0 || Some(points[c.uploaded - 1]) == c.last);
    if !prefix_kept || points.len() > c.capacity {
        TrailUpload::Rebuild
    } else if points.len() == c.uploaded {
        TrailUpload::Nothing
    } else {
        TrailUpload::Tail { from: c.uploaded }
    }
}

/// On-screen length below which a trail's segments are merged, px.
const MIN_SEGMENT_PX: f32 = 2.5;

/// The draws of a trail of `n` points: `(first point, stride, segments)`.
/// Segment k of a draw joins points first + k·stride and
/// min(first + (k + 1)·stride, n − 1), so the newest point is always reached.
///
/// * `min_stride`: points closer on screen than a pixel or two add nothing;
///   the caller passes the stride that makes segments about
///   [`MIN_SEGMENT_PX`] long (1 when they already are).
/// * The newest [`RECENT_POINTS`] segments are drawn at that stride. Older
///   points, when there are many, are drawn every `stride`-th, keeping that
///   part under [`OLDER_SEGMENT_BUDGET`] segments, so the cost of a frame stays
///   bounded however long the history (at most RECENT_POINTS +
///   OLDER_SEGMENT_BUDGET + one older stride's worth); the older part is
///   faded anyway, and drawn 1 px wide.
///
/// Strides are powers of two and draws start at multiples of them, so the
/// picture does not shimmer as the trail grows.
pub(super) fn draw_ranges(n: usize, min_stride: usize) -> Vec<(usize, usize, usize)> {
    if n < 2 {
        return Vec::new();
    }
    let last = n - 1;
    let s = min_stride.max(1).next_power_of_two();
    let recent = RECENT_POINTS * s;
    if last <= recent + OLDER_SEGMENT_BUDGET * s {
        return vec![(0, s, last.div_ceil(s))];
    }
    let older = last - recent;
    let so = older
        .div_ceil(OLDER_SEGMENT_BUDGET)
        .next_power_of_two()
        .max(s);
    let split = older / so * so;
    vec![(0, so, split / so), (split, s, (last - split).div_ceil(s))]
}

/// The stride that makes a trail's segments about [`MIN_SEGMENT_PX`] long on
/// screen, from its drawn length in the world (m) and the size of a pixel (m).
fn screen_stride(points: usize, world_length: f32, metres_per_pixel: f32) -> usize {
    if points < 2 || !(world_length > 0.0 && metres_per_pixel > 0.0) {
        return 1;
    }
    let px_per_segment = world_length / metres_per_pixel / (points - 1) as f32;
    let ratio = MIN_SEGMENT_PX / px_per_segment;
    if !ratio.is_finite() || ratio < 2.0 {
        return 1;
    }
    // The largest power of two not above the ratio.
    1 << (ratio.min(1e6) as usize).ilog2()
}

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
        let module = shader_module(device, "line.wgsl", include_str!("../../shaders/line.wgsl"));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(n: usize) -> Vec<TrailPoint> {
        (0..n)
            .map(|i| TrailPoint {
                anchor: [i as f32, 0.0, 0.0],
                offset: [0.0, i as f32, 0.0],
            })
            .collect()
    }

    #[test]
    fn appending_uploads_only_the_tail() {
        let p = pts(10);
        assert_eq!(plan_upload(None, 1, &p[..5]), TrailUpload::Rebuild);
        let state = TrailState {
            generation: 1,
            uploaded: 5,
            last: Some(p[4]),
            capacity: 1024,
            anchor_length: 0.0,
            offset_length: 0.0,
        };
        assert_eq!(plan_upload(Some(&state), 1, &p[..5]), TrailUpload::Nothing);
        assert_eq!(
            plan_upload(Some(&state), 1, &p),
            TrailUpload::Tail { from: 5 }
        );
    }

    #[test]
    fn long_trails_draw_a_bounded_number_of_segments() {
        assert!(draw_ranges(1, 1).is_empty());
        assert_eq!(draw_ranges(10, 1), vec![(0, 1, 9)]);
        assert_eq!(draw_ranges(10, 4), vec![(0, 4, 3)]);
        for min_stride in [1, 2, 8] {
            for n in [20_000, 100_000, 1_000_000, MAX_TRAIL_POINTS] {
                let r = draw_ranges(n, min_stride);
                let segments: usize = r.iter().map(|d| d.2).sum();
                // The recent part starts at a multiple of the older stride: up to one
                // older step more than RECENT_POINTS.
                let slack = r[0].1 / min_stride;
                assert!(
                    segments <= RECENT_POINTS + OLDER_SEGMENT_BUDGET + slack,
                    "{n}: {r:?}"
                );
                assert!(segments <= 6 * 1024, "{n}: {r:?}");
                // The newest part is drawn at the screen stride, up to the last point.
                let (first, step, count) = r[r.len() - 1];
                assert_eq!(step, min_stride, "{n}: {r:?}");
                assert!(first + count * step >= n - 1, "{n}: {r:?}");
                assert!(first + (count - 1) * step < n - 1, "{n}: {r:?}");
                // The older part starts at 0 and ends where the recent part starts.
                assert_eq!(r[0].0, 0);
                if r.len() == 2 {
                    assert_eq!(r[0].1 * r[0].2, first, "{n}: {r:?}");
                    assert!(r[0].1.is_power_of_two() && r[0].1 >= step);
                }
            }
        }
    }

    #[test]
    fn segments_shorter_than_two_pixels_are_merged() {
        // 1001 points over 1000 px: 1 px each, so every 2nd point.
        assert_eq!(screen_stride(1001, 1.0, 0.001), 2);
        // 10 px each: all of them.
        assert_eq!(screen_stride(101, 1.0, 0.001), 1);
        // 0.1 px each: every 16th (the power of two under 20).
        assert_eq!(screen_stride(10_001, 1.0, 0.001), 16);
        assert_eq!(screen_stride(1, 1.0, 0.001), 1);
        assert_eq!(screen_stride(100, 0.0, 0.001), 1);
        assert_eq!(screen_stride(100, 1.0, f32::NAN), 1);
    }

    #[test]
    fn reset_shrink_change_or_overflow_rebuilds() {
        let p = pts(10);
        let state = TrailState {
            generation: 1,
            uploaded: 5,
            last: Some(p[4]),
            capacity: 8,
            anchor_length: 0.0,
            offset_length: 0.0,
        };
        // A new generation (reset).
        assert_eq!(plan_upload(Some(&state), 2, &p[..6]), TrailUpload::Rebuild);
        // Fewer points than uploaded.
        assert_eq!(plan_upload(Some(&state), 1, &p[..3]), TrailUpload::Rebuild);
        // The prefix changed although the generation did not.
        let mut q = p.clone();
        q[4].offset[0] = 9.0;
        assert_eq!(plan_upload(Some(&state), 1, &q[..6]), TrailUpload::Rebuild);
        // More points than the buffer holds.
        assert_eq!(plan_upload(Some(&state), 1, &p[..9]), TrailUpload::Rebuild);
        assert_eq!(
            plan_upload(Some(&state), 1, &p[..8]),
            TrailUpload::Tail { from: 5 }
        );
    }
}
