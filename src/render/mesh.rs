//! Lit meshes: a unit sphere, a unit cylinder and a unit cube, drawn
//! instanced with one model matrix per sphere, cylinder or box of the scene
//! (`shaders/mesh.wgsl`): a lattice of hundreds of members is one draw.

use super::scene::{Color, Cuboid, Cylinder, Scene, Sphere};
use super::{depth_state, shader_module, GrowBuffer, PipelineShared, PipelineSpec};
use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec3};
use wgpu::util::DeviceExt;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

/// One sphere or cylinder: `world_from_mesh`, its normal matrix, its colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct MeshInstance {
    world_from_mesh: [[f32; 4]; 4],
    normal_from_mesh: [[f32; 3]; 3],
    color: [f32; 4],
}

/// Unit sphere about the origin: `stacks` rings from pole to pole, `slices` around.
fn unit_sphere(stacks: u32, slices: u32) -> (Vec<MeshVertex>, Vec<u32>) {
    let mut v = Vec::new();
    for i in 0..=stacks {
        let theta = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let phi = std::f32::consts::TAU * j as f32 / slices as f32;
            let p = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            v.push(MeshVertex {
                position: p,
                normal: p,
            });
        }
    }
    let mut idx = Vec::new();
    let row = slices + 1;
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b) = (i * row + j, (i + 1) * row + j);
            // Counter-clockwise seen from outside.
            idx.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    (v, idx)
}

/// Unit cylinder: radius 1 about the z axis, from z = 0 to z = 1, with caps.
fn unit_cylinder(slices: u32) -> (Vec<MeshVertex>, Vec<u32>) {
    let mut v = Vec::new();
    let mut idx = Vec::new();
    for j in 0..=slices {
        let phi = std::f32::consts::TAU * j as f32 / slices as f32;
        let (s, c) = phi.sin_cos();
        for z in [0.0, 1.0] {
            v.push(MeshVertex {
                position: [c, s, z],
                normal: [c, s, 0.0],
            });
        }
    }
    for j in 0..slices {
        let (a, b) = (2 * j, 2 * j + 2);
        idx.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
    }
    for (z, nz) in [(0.0_f32, -1.0_f32), (1.0, 1.0)] {
        let center = v.len() as u32;
        v.push(MeshVertex {
            position: [0.0, 0.0, z],
            normal: [0.0, 0.0, nz],
        });
        for j in 0..=slices {
            let phi = std::f32::consts::TAU * j as f32 / slices as f32;
            v.push(MeshVertex {
                position: [phi.cos(), phi.sin(), z],
                normal: [0.0, 0.0, nz],
            });
        }
        for j in 0..slices {
            let (a, b) = (center + 1 + j, center + 2 + j);
            if nz > 0.0 {
                idx.extend_from_slice(&[center, a, b]);
            } else {
                idx.extend_from_slice(&[center, b, a]);
            }
        }
    }
    (v, idx)
}

/// Unit cube: from −1 to 1 on each axis, flat-shaded (four vertices a face).
fn unit_cube() -> (Vec<MeshVertex>, Vec<u32>) {
    let mut v = Vec::new();
    let mut idx = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0_f32, 1.0] {
            let mut n = [0.0; 3];
            n[axis] = sign;
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = v.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let mut p = n;
                p[u] = a;
                p[w] = b;
                v.push(MeshVertex {
                    position: p,
                    normal: n,
                });
            }
            // Counter-clockwise seen from outside: u × w is +axis.
            if sign > 0.0 {
                idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
            } else {
                idx.extend_from_slice(&[base, base + 2, base + 1, base, base + 3, base + 2]);
            }
        }
    }
    (v, idx)
}

fn cuboid_instance(b: &Cuboid) -> Option<MeshInstance> {
    let [x, y, z] = b.half_axes;
    let ok = b.center.is_finite()
        && [x, y, z]
            .iter()
            .all(|a| a.is_finite() && a.length_squared() > 0.0);
    ok.then(|| {
        let linear = Mat3::from_cols(x, y, z);
        // Perpendicular axes: the inverse transpose scales each by 1/|a|².
        let normal = Mat3::from_cols(
            x / x.length_squared(),
            y / y.length_squared(),
            z / z.length_squared(),
        );
        instance(
            Mat4::from_translation(b.center) * Mat4::from_mat3(linear),
            normal,
            b.color,
        )
    })
}

fn instance(world_from_mesh: Mat4, normal_from_mesh: Mat3, color: Color) -> MeshInstance {
    MeshInstance {
        world_from_mesh: world_from_mesh.to_cols_array_2d(),
        normal_from_mesh: normal_from_mesh.to_cols_array_2d(),
        color: color.to_array(),
    }
}

fn sphere_instance(s: &Sphere) -> Option<MeshInstance> {
    (s.center.is_finite() && s.radius.is_finite() && s.radius > 0.0).then(|| {
        instance(
            Mat4::from_translation(s.center) * Mat4::from_scale(Vec3::splat(s.radius)),
            Mat3::IDENTITY,
            s.color,
        )
    })
}

fn cylinder_instance(c: &Cylinder) -> Option<MeshInstance> {
    let axis = c.end - c.start;
    let len = axis.length();
    if !(c.start.is_finite()
        && len.is_finite()
        && len > 0.0
        && c.radius.is_finite()
        && c.radius > 0.0)
    {
        return None;
    }
    let u = axis / len;
    let (e1, e2) = u.any_orthonormal_pair();
    let linear = Mat3::from_cols(e1 * c.radius, e2 * c.radius, axis);
    let normal = Mat3::from_cols(e1 / c.radius, e2 / c.radius, u / len);
    Some(instance(
        Mat4::from_translation(c.start) * Mat4::from_mat3(linear),
        normal,
        c.color,
    ))
}

/// The mesh buffers and the instances of this frame.
struct Mesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

impl Mesh {
    fn new(device: &wgpu::Device, label: &str, (v, idx): (Vec<MeshVertex>, Vec<u32>)) -> Self {
        Mesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&v),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&idx),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: idx.len() as u32,
        }
    }
}

/// How many instances of each mesh this frame draws.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct MeshDraws {
    small_spheres: u32,
    spheres: u32,
    /// Cylinders under [`THIN_CYLINDER_PX`] in radius on screen (lattice
    /// members), drawn with the coarse mesh, then the others.
    thin_cylinders: u32,
    cylinders: u32,
    cuboids: u32,
    /// Drawn into the shadow map only ([`Scene::shadow_casters`]).
    shadow_only: u32,
}

/// Spheres under this radius on screen (px) use the coarser mesh.
const SMALL_SPHERE_PX: f32 = 24.0;
/// Cylinders under this radius on screen (px) use the coarser mesh.
const THIN_CYLINDER_PX: f32 = 4.0;

pub(super) struct MeshPass {
    pipeline: wgpu::RenderPipeline,
    /// Depth only, from the sun: the shadow map (`vs_shadow` in `shaders/mesh.wgsl`).
    shadow_pipeline: wgpu::RenderPipeline,
    small_sphere: Mesh,
    sphere: Mesh,
    cylinder: Mesh,
    thin_cylinder: Mesh,
    cube: Mesh,
    instances: GrowBuffer,
}

impl MeshPass {
    /// The mesh pass: its pipelines, meshes and instance buffer.
    ///
    /// Long: the instanced mesh pipeline and its shadow pipeline made in order,
    /// sharing one vertex layout.
    pub(super) fn new(
        device: &wgpu::Device,
        shared: &PipelineShared<'_>,
        shadow_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let module = shader_module(device, "mesh.wgsl", include_str!("../../shaders/mesh.wgsl"));
        let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let instance_attrs = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
            6 => Float32x3, 7 => Float32x3, 8 => Float32x3, 9 => Float32x4
        ];
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &vertex_attrs,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attrs,
            }),
        ];
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &[Some(shadow_layout)],
                immediate_size: 0,
            });
        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_shadow"),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            primitive: wgpu::PrimitiveState {
                front_face: wgpu::FrontFace::Ccw,
                // Both faces: thin members and open ends still cast.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(depth_state(true, wgpu::CompareFunction::Less)),
            multisample: wgpu::MultisampleState::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        let layout = shared.layout(device, "mesh", &[]);
        let pipeline = shared.pipeline(
            device,
            PipelineSpec {
                label: "mesh",
                layout: &layout,
                module: &module,
                vertex_entry: "vs_main",
                fragment_entry: "fs_main",
                buffers: &buffers,
                primitive: wgpu::PrimitiveState {
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: Some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth: depth_state(true, wgpu::CompareFunction::Less),
                blend: None,
            },
        );
        MeshPass {
            pipeline,
            shadow_pipeline,
            small_sphere: Mesh::new(device, "unit sphere, coarse", unit_sphere(10, 20)),
            sphere: Mesh::new(device, "unit sphere", unit_sphere(24, 48)),
            cylinder: Mesh::new(device, "unit cylinder", unit_cylinder(40)),
            thin_cylinder: Mesh::new(device, "unit cylinder, coarse", unit_cylinder(8)),
            cube: Mesh::new(device, "unit cube", unit_cube()),
            instances: GrowBuffer::new(
                device,
                "mesh instances",
                wgpu::BufferUsages::VERTEX,
                64 * std::mem::size_of::<MeshInstance>() as u64,
            ),
        }
    }

    /// Uploads this frame's instances: small spheres, spheres, cylinders (an
    /// image `size` px large decides which spheres are small).
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        size: [u32; 2],
    ) -> MeshDraws {
        let small = |s: &&Sphere| {
            s.radius < SMALL_SPHERE_PX * scene.camera.metres_per_pixel(size[1], s.center)
        };
        let (small_spheres, spheres): (Vec<&Sphere>, Vec<&Sphere>) =
            scene.spheres.iter().partition(small);
        let mut all: Vec<MeshInstance> = small_spheres
            .into_iter()
            .filter_map(sphere_instance)
            .collect();
        let small_spheres = all.len() as u32;
        all.extend(spheres.into_iter().filter_map(sphere_instance));
        let spheres = all.len() as u32 - small_spheres;
        let thin = |c: &&Cylinder| {
            let mid = 0.5 * (c.start + c.end);
            c.radius < THIN_CYLINDER_PX * scene.camera.metres_per_pixel(size[1], mid)
        };
        let (thin_cylinders, cylinders): (Vec<&Cylinder>, Vec<&Cylinder>) =
            scene.cylinders.iter().partition(thin);
        let before = all.len() as u32;
        all.extend(thin_cylinders.into_iter().filter_map(cylinder_instance));
        let thin_cylinders = all.len() as u32 - before;
        all.extend(cylinders.into_iter().filter_map(cylinder_instance));
        let cylinders = all.len() as u32 - before - thin_cylinders;
        let before = all.len() as u32;
        all.extend(scene.cuboids.iter().filter_map(cuboid_instance));
        let cuboids = all.len() as u32 - before;
        let before = all.len() as u32;
        all.extend(scene.shadow_casters.iter().filter_map(cylinder_instance));
        let shadow_only = all.len() as u32 - before;
        self.instances
            .write(device, queue, bytemuck::cast_slice(&all));
        MeshDraws {
            small_spheres,
            spheres,
            thin_cylinders,
            cylinders,
            cuboids,
            shadow_only,
        }
    }

    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, draws: MeshDraws) {
        let runs = [
            (&self.small_sphere, draws.small_spheres),
            (&self.sphere, draws.spheres),
            (&self.thin_cylinder, draws.thin_cylinders),
            (&self.cylinder, draws.cylinders),
            (&self.cube, draws.cuboids),
        ];
        self.draw_with(pass, &self.pipeline, &runs);
    }

    /// The same instances into the shadow map, from the sun: every sphere and
    /// cylinder with the coarse meshes (the map's texels are coarser still).
    pub(super) fn draw_shadow(&self, pass: &mut wgpu::RenderPass<'_>, draws: MeshDraws) {
        let runs = [
            (&self.small_sphere, draws.small_spheres),
            (&self.small_sphere, draws.spheres),
            (&self.thin_cylinder, draws.thin_cylinders),
            (&self.thin_cylinder, draws.cylinders),
            (&self.cube, draws.cuboids),
            (&self.thin_cylinder, draws.shadow_only),
        ];
        self.draw_with(pass, &self.shadow_pipeline, &runs);
    }

    /// Draws `runs` (a mesh and its count of instances, in the instance
    /// buffer's order from its start) with `pipeline`.
    fn draw_with(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        runs: &[(&Mesh, u32)],
    ) {
        if runs.iter().all(|&(_, n)| n == 0) {
            return;
        }
        pass.set_pipeline(pipeline);
        let stride = std::mem::size_of::<MeshInstance>() as u64;
        let instances = &self.instances.buffer;
        // The instances are in the order of `counts`, one run per mesh.
        let mut first = 0;
        for &(mesh, count) in runs {
            // An offset slice instead of a first instance: WebGL2 has no base instance.
            let start = u64::from(first) * stride;
            first += count;
            if count == 0 {
                continue;
            }
            let end = start + u64::from(count) * stride;
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, instances.slice(start..end));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, 0..count);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_maps_the_unit_cylinder_onto_its_ends() {
        let c = Cylinder {
            start: Vec3::new(1.0, 2.0, 3.0),
            end: Vec3::new(1.0, 5.0, 3.0),
            radius: 0.5,
            color: Color::srgb(0, 0, 0),
        };
        let inst = cylinder_instance(&c).unwrap();
        let m = Mat4::from_cols_array_2d(&inst.world_from_mesh);
        assert!((m.transform_point3(Vec3::ZERO) - c.start).length() < 1e-6);
        assert!((m.transform_point3(Vec3::Z) - c.end).length() < 1e-6);
        let rim = m.transform_point3(Vec3::X);
        assert!(((rim - c.start).length() - 0.5).abs() < 1e-6);
        // The normal matrix keeps normals perpendicular to the surface.
        let n = Mat3::from_cols_array_2d(&inst.normal_from_mesh) * Vec3::X;
        assert!(n.normalize().dot((rim - c.start).normalize()) > 0.9999);
    }

    #[test]
    fn degenerate_or_non_finite_shapes_are_dropped() {
        let color = Color::srgb(1, 2, 3);
        assert!(cylinder_instance(&Cylinder {
            start: Vec3::ONE,
            end: Vec3::ONE,
            radius: 1.0,
            color
        })
        .is_none());
        assert!(sphere_instance(&Sphere {
            center: Vec3::new(f32::NAN, 0.0, 0.0),
            radius: 1.0,
            color
        })
        .is_none());
    }
}
