//! Text on top of the image, with no egui: a built-in 5 × 7 bitmap font whose
//! lit pixels are drawn as small rectangles (`shaders/overlay.wgsl`), plus
//! label panels and legend swatches.

use super::camera::Camera;
use super::scene::{Color, Corner, Label, LabelPlace, Scene};
use super::{depth_state, shader_module, GrowBuffer, PipelineShared, PipelineSpec};
use bytemuck::{Pod, Zeroable};

/// One rectangle in pixels (origin top-left) and its colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RectInstance {
    rect: [f32; 4],
    color: [f32; 4],
}

/// A corner of a rectangle's triangles, as `VertexIn` in `shaders/overlay.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct OverlayVertex {
    px: [f32; 2],
    color: [f32; 4],
}

/// The two triangles of each rectangle.
fn triangles(rects: &[RectInstance]) -> Vec<OverlayVertex> {
    rects
        .iter()
        .flat_map(|r| {
            let [x, y, w, h] = r.rect;
            let v = |px, py| OverlayVertex {
                px: [px, py],
                color: r.color,
            };
            [
                v(x, y),
                v(x + w, y),
                v(x, y + h),
                v(x, y + h),
                v(x + w, y),
                v(x + w, y + h),
            ]
        })
        .collect()
}

/// Glyphs for ASCII 32 (space) to 126 (`~`): 7 rows, top first, 5 bits each
/// (bit 4 is the leftmost column).
#[rustfmt::skip]
const ASCII: [[u8; 7]; 95] = [
    [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00], // ' '
    [0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04], // !
    [0x0A, 0x0A, 0x0A, 0x00, 0x00, 0x00, 0x00], // "
    [0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A], // #
    [0x04, 0x0F, 0x14, 0x0E, 0x05, 0x1E, 0x04], // $
    [0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03], // %
    [0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D], // &
    [0x0C, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00], // '
    [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02], // (
    [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08], // )
    [0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00], // *
    [0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00], // +
    [0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08], // ,
    [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00], // -
    [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C], // .
    [0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00], // /
    [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E], // 0
    [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E], // 1
    [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F], // 2
    [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E], // 3
    [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02], // 4
    [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E], // 5
    [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E], // 6
    [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08], // 7
    [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E], // 8
    [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C], // 9
    [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00], // :
    [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x04, 0x08], // ;
    [0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02], // <
    [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00], // =
    [0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08], // >
    [0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04], // ?
    [0x0E, 0x11, 0x01, 0x0D, 0x15, 0x15, 0x0E], // @
    [0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11], // A
    [0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E], // B
    [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E], // C
    [0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C], // D
    [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F], // E
    [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10], // F
    [0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F], // G
    [0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11], // H
    [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E], // I
    [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C], // J
    [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11], // K
    [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F], // L
    [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11], // M
    [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11], // N
    [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E], // O
    [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10], // P
    [0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D], // Q
    [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11], // R
    [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E], // S
    [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04], // T
    [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E], // U
    [0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04], // V
    [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A], // W
    [0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11], // X
    [0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04], // Y
    [0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F], // Z
    [0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E], // [
    [0x00, 0x10, 0x08, 0x04, 0x02, 0x01, 0x00], // backslash
    [0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E], // ]
    [0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00], // ^
    [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F], // _
    [0x08, 0x04, 0x02, 0x00, 0x00, 0x00, 0x00], // `
    [0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F], // a
    [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E], // b
    [0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E], // c
    [0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F], // d
    [0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E], // e
    [0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08], // f
    [0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E], // g
    [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11], // h
    [0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E], // i
    [0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C], // j
    [0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12], // k
    [0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E], // l
    [0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11], // m
    [0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11], // n
    [0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E], // o
    [0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10], // p
    [0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01], // q
    [0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10], // r
    [0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E], // s
    [0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06], // t
    [0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D], // u
    [0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04], // v
    [0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A], // w
    [0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11], // x
    [0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E], // y
    [0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F], // z
    [0x02, 0x04, 0x04, 0x08, 0x04, 0x04, 0x02], // {
    [0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04], // |
    [0x08, 0x04, 0x04, 0x02, 0x04, 0x04, 0x08], // }
    [0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00], // ~
];

/// The glyph of `c`; characters the font lacks are drawn as a hollow box.
fn glyph(c: char) -> [u8; 7] {
    match c {
        ' '..='~' => ASCII[c as usize - 32],
        '×' => [0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x00],
        '°' => [0x0C, 0x12, 0x12, 0x0C, 0x00, 0x00, 0x00],
        'φ' => [0x04, 0x0E, 0x15, 0x15, 0x15, 0x0E, 0x04],
        'ω' => [0x00, 0x00, 0x0A, 0x11, 0x15, 0x15, 0x0A],
        '—' | '–' | '−' => ASCII[b'-' as usize - 32],
        _ => [0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F],
    }
}

/// Advance per character and line height, in font pixels.
const ADVANCE: u32 = 6;
const LINE: u32 = 10;
/// Padding inside a label panel, and the gap between stacked labels, font pixels.
const PAD: u32 = 3;
const GAP: u32 = 2;
/// Margin from the image edge, font pixels.
const MARGIN: u32 = 5;
/// Legend swatch width and gap after it, font pixels.
const SWATCH: u32 = 10;

/// Font pixel size for an image `size` px large: 1 up to 360 px tall, 2 at
/// 720 px, …, as for a 16:9 image of the same width when the image is
/// narrower than that (a portrait image keeps its labels within its width).
pub(super) fn default_text_scale(size: [u32; 2]) -> u32 {
    let height = size[1].min(size[0].saturating_mul(9) / 16);
    height.div_ceil(360).max(1)
}

fn rect(x: f32, y: f32, w: f32, h: f32, color: Color) -> RectInstance {
    RectInstance {
        rect: [x, y, w, h],
        color: color.to_array(),
    }
}

/// Size of a label's panel in pixels.
fn label_size(label: &Label, s: u32) -> [u32; 2] {
    let lines: Vec<&str> = label.text.lines().collect();
    let chars = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0) as u32;
    let swatch = if label.swatch.is_some() {
        SWATCH + 3
    } else {
        0
    };
    let w = swatch + chars * ADVANCE - u32::from(chars > 0) + 2 * PAD;
    let h = lines.len().max(1) as u32 * LINE - 3 + 2 * PAD;
    [w * s, h * s]
}

/// Rectangles of one label whose panel's top-left corner is at (x, y) px.
fn draw_label(out: &mut Vec<RectInstance>, label: &Label, x: f32, y: f32, s: u32) {
    let [w, h] = label_size(label, s);
    let sf = s as f32;
    if let Some(bg) = label.background {
        out.push(rect(x, y, w as f32, h as f32, bg));
    }
    let mut tx = x + (PAD * s) as f32;
    let ty = y + (PAD * s) as f32;
    if let Some(c) = label.swatch {
        out.push(rect(tx, ty + 2.0 * sf, SWATCH as f32 * sf, 3.0 * sf, c));
        tx += (SWATCH + 3) as f32 * sf;
    }
    for (row, line) in label.text.lines().enumerate() {
        let ly = ty + (row as u32 * LINE * s) as f32;
        for (col, c) in line.chars().enumerate() {
            let gx = tx + (col as u32 * ADVANCE * s) as f32;
            for (r, bits) in glyph(c).iter().enumerate() {
                // Runs of lit pixels become one rectangle.
                let mut bit = 0;
                while bit < 5 {
                    if bits & (0x10 >> bit) == 0 {
                        bit += 1;
                        continue;
                    }
                    let start = bit;
                    while bit < 5 && bits & (0x10 >> bit) != 0 {
                        bit += 1;
                    }
                    out.push(rect(
                        gx + start as f32 * sf,
                        ly + r as f32 * sf,
                        (bit - start) as f32 * sf,
                        sf,
                        label.color,
                    ));
                }
            }
        }
    }
}

/// Lays the labels out: corner labels stacked from their corner inward in
/// the order given, world labels beside their projected point, moved down
/// (then up) by a row at a time, up to a few rows, where they would overlap
/// a label placed before them; so labels never overlap where there is room.
pub(super) fn layout(
    labels: &[Label],
    camera: &Camera,
    size: [u32; 2],
    s: u32,
) -> Vec<RectInstance> {
    let mut out = Vec::new();
    let (w, h) = (size[0] as f32, size[1] as f32);
    let margin = (MARGIN * s) as f32;
    let gap = (GAP * s) as f32;
    // Every label's rectangle so far (x, y, width, height), px.
    let mut placed: Vec<[f32; 4]> = Vec::new();
    for corner in [
        Corner::TopLeft,
        Corner::TopRight,
        Corner::BottomLeft,
        Corner::BottomRight,
    ] {
        let stack: Vec<&Label> = labels
            .iter()
            .filter(|l| l.place == LabelPlace::Corner(corner))
            .collect();
        let total: f32 = stack
            .iter()
            .map(|l| label_size(l, s)[1] as f32 + gap)
            .sum::<f32>()
            - gap;
        let mut y = match corner {
            Corner::TopLeft | Corner::TopRight => margin,
            Corner::BottomLeft | Corner::BottomRight => h - margin - total,
        };
        for l in stack {
            let [lw, lh] = label_size(l, s);
            let x = match corner {
                Corner::TopLeft | Corner::BottomLeft => margin,
                Corner::TopRight | Corner::BottomRight => w - margin - lw as f32,
            };
            placed.push([x, y, lw as f32, lh as f32]);
            draw_label(&mut out, l, x, y, s);
            y += lh as f32 + gap;
        }
    }
    let overlaps = |r: [f32; 4], placed: &[[f32; 4]]| {
        placed.iter().any(|q| {
            r[0] < q[0] + q[2] && q[0] < r[0] + r[2] && r[1] < q[1] + q[3] && q[1] < r[1] + r[3]
        })
    };
    for l in labels {
        if let LabelPlace::World(p) = l.place {
            if let Some([px, py]) = camera.pixel_from_world(size, p) {
                let [lw, lh] = label_size(l, s).map(|v| v as f32);
                let (x, y0) = (px + 2.0 * s as f32, py - lh);
                let step = lh + gap;
                let y = [0.0, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0]
                    .into_iter()
                    .map(|k| y0 + k * step)
                    .find(|&y| !overlaps([x, y, lw, lh], &placed))
                    .unwrap_or(y0);
                placed.push([x, y, lw, lh]);
                draw_label(&mut out, l, x, y, s);
            }
        }
    }
    out
}

pub(super) struct OverlayPass {
    pipeline: wgpu::RenderPipeline,
    rects: GrowBuffer,
}

impl OverlayPass {
    pub(super) fn new(device: &wgpu::Device, shared: &PipelineShared<'_>) -> Self {
        let module = shader_module(
            device,
            "overlay.wgsl",
            include_str!("../../shaders/overlay.wgsl"),
        );
        let layout = shared.layout(device, "overlay", &[]);
        let attrs = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4];
        let pipeline = shared.pipeline(
            device,
            PipelineSpec {
                label: "overlay",
                layout: &layout,
                module: &module,
                vertex_entry: "vs_main",
                fragment_entry: "fs_main",
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<OverlayVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attrs,
                })],
                primitive: wgpu::PrimitiveState::default(),
                depth: depth_state(false, wgpu::CompareFunction::Always),
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            },
        );
        OverlayPass {
            pipeline,
            rects: GrowBuffer::new(
                device,
                "overlay vertices",
                wgpu::BufferUsages::VERTEX,
                6 * 1024 * std::mem::size_of::<OverlayVertex>() as u64,
            ),
        }
    }

    /// Uploads the labels' triangles; returns how many vertices there are.
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        size: [u32; 2],
        text_scale: u32,
    ) -> u32 {
        let vertices = triangles(&layout(
            &scene.labels,
            &scene.camera,
            size,
            text_scale.max(1),
        ));
        self.rects
            .write(device, queue, bytemuck::cast_slice(&vertices));
        vertices.len() as u32
    }

    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, count: u32) {
        if count == 0 {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        let end = u64::from(count) * std::mem::size_of::<OverlayVertex>() as u64;
        pass.set_vertex_buffer(0, self.rects.buffer.slice(..end));
        pass.draw(0..count, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::camera::Projection;
    use glam::Vec3;

    #[test]
    fn labels_stack_inside_their_corner() {
        let cam = Camera {
            eye: Vec3::new(0.0, -5.0, 0.0),
            target: Vec3::ZERO,
            up: Vec3::Z,
            projection: Projection::Perspective {
                fov_y: 0.8,
                near: 0.1,
                far: 50.0,
            },
        };
        let white = Color::srgb(255, 255, 255);
        let label = |text: &str, corner| Label {
            text: text.into(),
            place: LabelPlace::Corner(corner),
            color: white,
            background: Some(white),
            swatch: None,
        };
        let labels = [
            label("SWAY ×10", Corner::TopRight),
            label("a\nb", Corner::BottomLeft),
            label("t = 1 s", Corner::BottomLeft),
        ];
        let rects = layout(&labels, &cam, [480, 270], 1);
        for r in &rects {
            let [x, y, w, h] = r.rect;
            assert!(
                x >= 0.0 && y >= 0.0 && x + w <= 480.0 && y + h <= 270.0,
                "{r:?}"
            );
        }
        // The two bottom-left panels do not overlap.
        let panels: Vec<_> = rects.iter().filter(|r| r.rect[0] == 5.0).collect();
        assert_eq!(panels.len(), 2);
        let (a, b) = (panels[0].rect, panels[1].rect);
        assert!(a[1] + a[3] <= b[1], "{a:?} {b:?}");
    }

    #[test]
    fn every_printable_ascii_character_has_a_glyph() {
        for c in ' '..='~' {
            let g = glyph(c);
            assert!(g.iter().all(|row| *row < 32), "{c}");
            assert_eq!(c == ' ', g.iter().all(|row| *row == 0), "{c}");
        }
    }
}
