//! The ground disc with its grid and the payloads' shadows (`shaders/ground.wgsl`).

use super::scene::{srgb_from_linear, Color, Ground, Lighting};
use super::{depth_state, shader_module, PipelineShared, PipelineSpec};
use bytemuck::{Pod, Zeroable};

/// As `Ground` in `shaders/ground.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(super) struct GroundUniform {
    square: [f32; 4],
    grid: [f32; 4],
    color: [f32; 4],
    line_color: [f32; 4],
    background: [f32; 4],
    zenith: [f32; 4],
    shadows: [[f32; 4]; Ground::MAX_SHADOWS],
}

impl GroundUniform {
    /// The uniform of `ground` lit by `lighting` (a flat ground facing +z is
    /// lit the same everywhere: hemisphere sky term plus the light's z share).
    /// `encode_srgb`: the colours are given sRGB-encoded (for a non-sRGB target).
    pub(super) fn new(
        ground: Option<&Ground>,
        lighting: &Lighting,
        background: Color,
        encode_srgb: bool,
    ) -> Self {
        let Some(g) = ground else {
            return GroundUniform::zeroed();
        };
        let out = |c: [f32; 4]| {
            if encode_srgb {
                [
                    srgb_from_linear(c[0]),
                    srgb_from_linear(c[1]),
                    srgb_from_linear(c[2]),
                    c[3],
                ]
            } else {
                c
            }
        };
        let l = lighting.toward_light.normalize_or(glam::Vec3::Z);
        let light = lighting.intensity * l.z.max(0.0);
        let lit = |c: Color| {
            [
                c.r * (lighting.sky.r + light),
                c.g * (lighting.sky.g + light),
                c.b * (lighting.sky.b + light),
                c.a,
            ]
        };
        let mut shadows = [[0.0; 4]; Ground::MAX_SHADOWS];
        let mut count = 0;
        let finite = g.shadows.iter().filter(|s| {
            s.center.iter().all(|c| c.is_finite()) && s.radius.is_finite() && s.radius > 0.0
        });
        for (slot, s) in shadows.iter_mut().zip(finite) {
            count += 1;
            *slot = [
                s.center[0],
                s.center[1],
                s.radius,
                s.darkness.clamp(0.0, 1.0),
            ];
        }
        let spacing = g.grid_spacing.filter(|s| s.is_finite() && *s > 0.0);
        // In a shadow only the sky lights the ground: the share of its light
        // left (the colours are mixed as the target holds them: encoded).
        let sky = (lighting.sky.r + lighting.sky.g + lighting.sky.b) / 3.0;
        let shade = sky / (sky + light).max(1e-6);
        let shade = if encode_srgb {
            shade.powf(1.0 / 2.4)
        } else {
            shade
        };
        GroundUniform {
            square: [g.center.x, g.center.y, g.center.z, g.half_extent],
            grid: [
                spacing.unwrap_or(1.0),
                if spacing.is_some() { 1.0 } else { 0.0 },
                count as f32,
                shade,
            ],
            color: out(lit(g.color)),
            line_color: out(lit(g.line_color)),
            background: out(background.to_array()),
            // A deeper, bluer sky overhead than at the horizon.
            zenith: out([
                0.55 * background.r,
                0.68 * background.g,
                0.92 * background.b,
                1.0,
            ]),
            shadows,
        }
    }
}

pub(super) struct GroundPass {
    pipeline: wgpu::RenderPipeline,
    /// The sky's gradient behind everything (perspective views).
    sky: wgpu::RenderPipeline,
}

impl GroundPass {
    pub(super) fn new(device: &wgpu::Device, shared: &PipelineShared<'_>) -> Self {
        let module = shader_module(
            device,
            "ground.wgsl",
            include_str!("../../shaders/ground.wgsl"),
        );
        let layout = shared.layout(device, "ground", &[]);
        let pipeline = shared.pipeline(
            device,
            PipelineSpec {
                label: "ground",
                layout: &layout,
                module: &module,
                vertex_entry: "vs_main",
                fragment_entry: "fs_main",
                buffers: &[],
                primitive: wgpu::PrimitiveState::default(),
                // Drawn first, under everything: no depth test or write (cheaper,
                // and it covers most of the image).
                depth: depth_state(false, wgpu::CompareFunction::Always),
                blend: None,
            },
        );
        let sky = shared.pipeline(
            device,
            PipelineSpec {
                label: "sky",
                layout: &layout,
                module: &module,
                vertex_entry: "vs_sky",
                fragment_entry: "fs_sky",
                buffers: &[],
                primitive: wgpu::PrimitiveState::default(),
                depth: depth_state(false, wgpu::CompareFunction::Always),
                blend: None,
            },
        );
        GroundPass { pipeline, sky }
    }

    /// The sky (when `sky`: a perspective view), then the ground.
    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, sky: bool) {
        if sky {
            pass.set_pipeline(&self.sky);
            pass.draw(0..3, 0..1);
        }
        pass.set_pipeline(&self.pipeline);
        pass.draw(0..48, 0..1);
    }
}
