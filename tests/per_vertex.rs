//! The paper's own composition, kept as a benchmark row (`lut.per_vertex`): the air evaluated at
//! the vertices of the 15° dome and interpolated across its triangles. Checked against its CPU
//! mirror: the f64 air at the three vertices of the triangle each pixel's ray crosses, mixed by
//! the ray's barycentric coordinates on that flat triangle — what the rasteriser's
//! perspective-correct interpolation of a vertex attribute computes.

mod common;

use common::gpu;
use skydome::frame::display::{as_read_back, Display};
use skydome::frame::dome::DomeMesh;
use skydome::frame::shading::air;
use skydome::frame::uniforms::{FrameParams, Output, SceneLight, ShaderFeatures, SkyLight, Terms};
use skydome::gpu::blocking::read_buffer_copy;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::render::{Camera, SkyRenderer, SkyTarget, SkyView};
use skydome::scene::SkyParams;
use skydome_harness::bench::radiance_format;
use skydome_harness::headless::render_frame;

/// The triangle of `mesh` that the ray from the centre along `d` crosses, and the ray's
/// barycentric weights of its three vertices (Möller–Trumbore).
fn crossing(mesh: &DomeMesh, d: glam::DVec3) -> Option<([usize; 3], [f64; 3])> {
    let at = |i: u32| glam::Vec3::from(mesh.vertices[i as usize]).as_dvec3();
    mesh.indices.chunks_exact(3).find_map(|t| {
        let (a, b, c) = (at(t[0]), at(t[1]), at(t[2]));
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            return None;
        }
        let s = -a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t_hit = e2.dot(q) / det;
        let eps = 1e-9;
        (u >= -eps && v >= -eps && u + v <= 1.0 + eps && t_hit > 0.0)
            .then(|| ([0, 1, 2].map(|k| t[k] as usize), [1.0 - u - v, u, v]))
    })
}

#[test]
fn per_vertex_air_is_the_vertices_air_interpolated() {
    let Some(ctx) = gpu() else { return };
    // The renderer's dome (src/render/sky.rs): the paper's 15° mesh with its ground half.
    let mesh = DomeMesh::new(15.0, 15.0, true).unwrap();
    for (name, azimuth, elevation) in [("clear", 180.0, 10.0), ("sunset", 265.0, 5.0)] {
        let mut p = SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap();
        // The preset's own `render.lut`, not the sunset's quality budget's choice.
        p.render.quality = skydome::quality::Quality::Fixed;
        p.render.lut.per_vertex = true;
        let camera = Camera {
            azimuth,
            elevation,
            fov_y: 70.0,
            width: 96,
            height: 64,
        };
        let mut sky = SkyRenderer::new(ctx, SkyTarget::color(radiance_format(ctx)), &p).unwrap();
        // The air alone, in radiance: what the vertices carry.
        sky.set_terms(Terms {
            air: true,
            ..Terms::NONE
        });
        let frame = render_frame(ctx, &mut sky, &camera, 0.0).unwrap();
        let gpu_light: SkyLight =
            bytemuck::pod_read_unaligned(&read_buffer_copy(ctx, sky.meter_buffer()).unwrap());

        let model = skydome::lut::for_method(&p.atmosphere, &p.render.lut);
        let mut light = SceneLight::new(&p, model.as_ref());
        // The ground is lit by the GPU's metered zenith sky (its own test bounds it by 1 %).
        light.ambient = [0, 1, 2].map(|c| f64::from(gpu_light.ambient[c]));
        let view = SkyView::from(&camera);
        let f = FrameParams::new(&p, &light, &view, Output::Linear, 0);
        let features = ShaderFeatures::for_scene(&p);
        let vertex_air: Vec<Rgb> = mesh
            .vertices
            .iter()
            .map(|v| air(model.as_ref(), &f, features, v.map(f64::from)).radiance)
            .collect();
        let colour = Display::for_scene(&p).colour;
        let inv = view.clip_from_enu.as_dmat4().inverse();
        // The pixel centre's ray, as the rasteriser samples it.
        let ray = |x: u32, y: u32| {
            let ndc = glam::DVec3::new(
                (f64::from(x) + 0.5) / f64::from(camera.width) * 2.0 - 1.0,
                1.0 - (f64::from(y) + 0.5) / f64::from(camera.height) * 2.0,
                0.5,
            );
            inv.project_point3(ndc).normalize()
        };
        // Relative to the value or to 1e-3 of the zenith sky, whichever is larger; where the
        // target is f16 (GL), whose subnormals below 6.1e-5 step by 2^-24 = 6e-8, also to 2e-5
        // (half a step is 0.15 % of it; sunset's ground is 1.6e-6, where it would be 2 %).
        let mut floor = 1e-3 * light.ambient.iter().sum::<f64>() / 3.0;
        if radiance_format(ctx) == wgpu::TextureFormat::Rgba16Float {
            floor = floor.max(2e-5);
        }
        let (mut worst, mut sum, mut count) = (0.0f64, 0.0, 0usize);
        for y in (0..camera.height).step_by(3) {
            for x in (0..camera.width).step_by(3) {
                let d = ray(x, y);
                let (tri, bary) = crossing(&mesh, d).expect("every ray crosses the dome");
                let got = frame.radiance[(y * camera.width + x) as usize];
                // The target holds colour brought into the gamut: the mirror takes the same way.
                let mixed: Rgb =
                    std::array::from_fn(|c| (0..3).map(|k| bary[k] * vertex_air[tri[k]][c]).sum());
                let mixed = as_read_back(&colour, mixed);
                for c in 0..3 {
                    let want = mixed[c];
                    let e = (f64::from(got[c]) - want).abs() / want.max(floor);
                    worst = worst.max(e);
                    sum += e;
                    count += 1;
                }
            }
        }
        let mean = sum / count as f64;
        eprintln!("{name}: per-vertex air vs its f64 mirror: mean {mean:.2e}, max {worst:.2e}");
        // Each vertex's air comes through the LUT slice: the sampled-sky budget of
        // tests/gpu_lut.rs (max 1 %, mean 0.1 %), which a convex mix of three cannot exceed;
        // the interpolation itself is f32 (1e-6), the target f16 on GL (4.9e-4).
        assert!(worst < 0.011, "{name}: max {worst:.3e}");
        assert!(mean < 1.5e-3, "{name}: mean {mean:.3e}");
        // And it is not the per-pixel air: between the vertices it misses the sky's shape.
        let per_pixel: Vec<f64> = (0..camera.height)
            .step_by(3)
            .flat_map(|y| (0..camera.width).step_by(3).map(move |x| (x, y)))
            .map(|(x, y)| {
                let d = ray(x, y).to_array();
                let want = air(model.as_ref(), &f, features, d).radiance[2];
                let got = f64::from(frame.radiance[(y * camera.width + x) as usize][2]);
                (got - want).abs() / want.max(floor)
            })
            .collect();
        let off = per_pixel.iter().copied().fold(0.0, f64::max);
        assert!(
            off > 0.02,
            "{name}: per-vertex within {off:.3e} of per-pixel everywhere"
        );
    }
}
