//! What the project's own tools and tests look at inside a renderer (its passes' textures and
//! buffers, its bakers, its pipeline count) and the term ablation of `skydome frametime`: with
//! the `internals` feature only, for a host draws through [`SkyRenderer::draw`] and lights its
//! scene from [`SkyRenderer::lighting_buffer`].

use crate::frame::uniforms::Terms;
use crate::passes::{CloudBaker, LutBaker};

use super::SkyRenderer;

impl SkyRenderer {
    /// Compiles in only `terms` (all by default): for measuring what each term of the frame
    /// costs (`skydome frametime --ablate`). The next prepare applies it.
    pub fn set_terms(&mut self, terms: Terms) {
        self.terms = terms;
        self.prepared = false;
        self.lighting_key = None;
        self.mix_key = None;
    }

    /// The meter's output (`SkyLight`: the ambient light, the sunlight and moonlight at the
    /// viewer in physical units, ln fEx straight up, and the exposure), written by
    /// [`SkyRenderer::prepare`] when the air changes: the dome's own input. A host lights its scene from
    /// [`SkyRenderer::lighting_buffer`] instead, whose values are exposed; this one is for reading the
    /// exposure back (`COPY_SRC`). The buffer lives as long as the renderer.
    #[must_use]
    pub fn meter_buffer(&self) -> &wgpu::Buffer {
        &self.meter.light
    }

    /// The aerial-perspective volume's textures (in-scattering × exposure, transmittance;
    /// `size × size·slices`, rgba16float), for inspection; valid as
    /// [`SkyRenderer::aerial_bind_group`] is.
    #[must_use]
    pub fn aerial_textures(&self) -> [&wgpu::Texture; 2] {
        [&self.aerial.inscatter, &self.aerial.transmittance]
    }

    /// The LUT baker (textures, generation), for inspection: replaced when a prepare changes
    /// `render.lut`.
    #[must_use]
    pub fn luts(&self) -> &LutBaker {
        &self.luts
    }

    /// The panorama the dome fetches the air from (`shaders/frame/panorama.wgsl`, rgba16float):
    /// the radiance times the exposure with the clouds' phase, and ln fEx (2 × 2 placeholders
    /// while `lut.panorama` is 0 or the method is per pixel), for inspection; reallocated when a
    /// prepare changes `lut.panorama`.
    #[must_use]
    pub fn panorama_textures(&self) -> [&wgpu::Texture; 2] {
        [&self.panorama.radiance, &self.panorama.extinction]
    }

    /// The mix of the cloud layers (`shaders/clouds/mix.wgsl`, r16float; written only while
    /// `render.premix_clouds` is on and the scene has clouds: whole for a new scene, a band of
    /// its rows a frame while the layers drift slowly), for inspection; reallocated with the
    /// cloud texture.
    #[must_use]
    pub fn cloud_mix_texture(&self) -> &wgpu::Texture {
        &self.cloud_mix.texture
    }

    /// The cloud baker (texture, generation), for inspection: its texture is reallocated when a
    /// prepare changes `clouds.noise.size` or `.format`.
    #[must_use]
    pub fn clouds(&self) -> &CloudBaker {
        &self.clouds
    }

    /// How many dome pipelines it has compiled (one per combination of shader features met,
    /// kept for the renderer's life: at most 2·2·2 per method and step count).
    #[must_use]
    pub fn pipelines_compiled(&self) -> usize {
        self.pipelines.len()
    }
}
