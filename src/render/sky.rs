//! [`SkyRenderer`]: the sky as a drop-in for any wgpu renderer. It owns the LUTs and the cloud
//! texture, re-bakes each only when what it depends on changes, and draws the dome into the
//! caller's render pass.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use crate::clouds::{layer_offsets, CloudParams};
use crate::frame::dome::DomeMesh;
use crate::frame::lighting::{LIGHTING_ROWS, LIGHTING_SPREAD, LIGHTING_STEP};
use crate::frame::quality::{resolve_quality, shipped_table};
use crate::frame::uniforms::{
    largest_value, FrameParams, Output, SceneLight, ShaderFeatures, Terms,
};
use crate::frame::SkyView;
use crate::gpu::bindings::uniform_buffer;
use crate::gpu::GpuContext;
use crate::passes::clouds::mix::{drift, remixed_rows, CloudMix};
use crate::passes::frame::aerial::AerialPass;
use crate::passes::frame::lighting::LightingPass;
use crate::passes::frame::meter::{Meter, MeterParams};
use crate::passes::frame::panorama::Panorama;
use crate::passes::frame::sky_dome::{self, SkyTarget, ViewRing, BINDINGS as DOME_BINDINGS};
use crate::passes::frame::sky_slice::SkySlicePass;
use crate::passes::frame::sprites::{self, Sprites};
use crate::passes::variants::{compute_main, shader_module};
use crate::passes::{CloudBaker, LutBaker};
use crate::quality::{BenchTable, Choice};
use crate::scene::SkyParams;
use crate::Error;

use super::graph::{changed_keys, plan, Node, Nodes, GRAPH};
use super::receipts::{Receipts, Verdict};

#[cfg(feature = "internals")]
mod inspect;

/// A view's slot in this frame's uniforms, from [`SkyRenderer::prepare_view`], for
/// [`SkyRenderer::draw`]: valid until the next prepare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PreparedView {
    offset: u32,
    frame: u64,
}

/// What a [`SkyRenderer::prepare`] recorded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UpdateReport {
    /// The scattering LUTs are re-baked (in the frame's encoder).
    pub luts_baked: bool,
    /// Of those, the medium's own tables too (the physical tier's τ and Ψ): not when only the
    /// viewer's altitude changed.
    pub medium_baked: bool,
    /// The cloud texture is re-baked.
    pub clouds_baked: bool,
    /// The air is resolved again: the sky slice, the light meter and the panorama (not when
    /// only the clouds, their plane or the stars changed).
    pub air_baked: bool,
}

/// The sky renderer: a pass any wgpu renderer records. Once a frame, [`Self::prepare`] records
/// into the host's encoder what the frame's parameters need (re-bakes of what changed, the
/// sky slice, the light meter); then [`Self::draw`] draws the dome into the host's render pass,
/// once per view. It never submits and never waits on the device.
pub struct SkyRenderer {
    ctx: GpuContext,
    target: SkyTarget,
    luts: LutBaker,
    clouds: CloudBaker,
    layout: wgpu::BindGroupLayout,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    /// One pipeline per set of terms a scene has needed so far.
    pipelines: HashMap<ShaderFeatures, wgpu::RenderPipeline>,
    /// The scene's terms (the sprites' and the compute passes'; the dome's two halves' follow
    /// from them, [`ShaderFeatures::dome_halves`]).
    features: ShaderFeatures,
    group: wgpu::BindGroup,
    slice: SkySlicePass,
    meter: Meter,
    panorama: Panorama,
    cloud_mix: CloudMix,
    /// The sun's, the moon's, the planets' and the stars' sprites over the dome.
    sprites: Sprites,
    /// The sky's light for the host (shaders/frame/lighting.wgsl), once a frame.
    lighting: LightingPass,
    /// The aerial-perspective volume (shaders/frame/aerial.wgsl), baked with the air.
    aerial: AerialPass,
    /// The terms pipelines may compile in ([`Self::set_terms`]).
    terms: Terms,
    views: ViewRing,
    /// Counts the prepares: a [`PreparedView`] is drawn in the frame it was prepared for.
    frame: u64,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    cloud_uniforms: wgpu::Buffer,
    cloud_sampler: wgpu::Sampler,
    /// The parameters of the last prepare, or those it was created for.
    params: SkyParams,
    /// Whether `params` have been prepared (false before the first prepare: nothing baked).
    prepared: bool,
    /// What `params` resolved to (a [`Quality::Auto`](crate::quality::Quality::Auto) choice applied).
    resolved: SkyParams,
    light: SceneLight,
    time: f64,
    choice: Option<Choice>,
    table: Option<BenchTable>,
    /// Whether the bakes recorded so far ran on the GPU.
    receipts: Receipts,
    /// What the light probe last measured: the scene's generation, and the clouds' layer
    /// offsets at its last turn (None: it measures whole at the next prepare).
    lighting_key: Option<(u64, Vec<[f32; 2]>)>,
    /// Counts the scenes `apply` resolved: what the probe and the cloud mix key on, instead of
    /// comparing whole parameter sets every frame.
    scene_generation: u64,
    /// Which share of the probe's rows the next drifting frame measures.
    lighting_turn: u32,
    /// What the cloud mix last mixed: the resolved scene and the clouds' generation, and the
    /// layers' offsets (None: mix it whole at the next prepare).
    mix_key: Option<MixKey>,
    /// The first of the mix's rows the next drifting frame re-mixes.
    mix_row: u32,
}

/// What the cloud mix holds: the scene's and the clouds' generations it mixed, and the
/// layers' offsets of its latest rows.
type MixKey = ((u64, u64), Vec<[f32; 2]>);

impl SkyRenderer {
    /// Creates the renderer for `target` with the textures and pipelines `params` needs. It
    /// records no work: the first [`Self::prepare`] bakes.
    pub fn new(ctx: &GpuContext, target: SkyTarget, params: &SkyParams) -> Result<Self, Error> {
        let device = &ctx.device;
        let (resolved, _) = resolve_quality(params, shipped_table()?, None)?;
        let luts = LutBaker::new(ctx, resolved.render.lut)?;
        let clouds = CloudBaker::new(ctx, resolved.clouds.noise)?;
        let layout = DOME_BINDINGS.layout(device, wgpu::TextureFormat::Rgba32Float);
        let (module, pipeline_layout) = shader_module(ctx, DOME_BINDINGS.shader, &[], &[&layout])?;
        let mesh = DomeMesh::new(15.0, 15.0, true).map_err(|e| Error::Operation {
            during: "building the dome".into(),
            message: e.to_string(),
        })?;
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("dome vertices"),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("dome indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let cloud_uniforms = uniform_buffer(device, "clouds", std::mem::size_of::<CloudParams>());
        let lighting = LightingPass::new(ctx, &layout)?;
        let slice = SkySlicePass::new(ctx, &luts)?;
        let meter = Meter::new(ctx, &luts, &slice)?;
        let mut aerial = AerialPass::new(ctx, resolved.render.aerial);
        aerial.rebind(ctx, resolved.render.aerial, &luts, &meter.light);
        let mut panorama = Panorama::new(ctx, resolved.render.lut.panorama)?;
        panorama.rebind(ctx, luts.uniforms(), slice.texture(), &meter.light);
        let views = ViewRing::new(ctx, 4);
        let repeat = wgpu::AddressMode::Repeat;
        let cloud_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("clouds"),
            address_mode_u: repeat,
            address_mode_v: repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let cloud_mix = CloudMix::new(ctx, clouds.texture(), &cloud_uniforms, &cloud_sampler)?;
        let sprites = Sprites::new(ctx, &layout)?;
        let group = Self::make_group(
            ctx,
            &layout,
            (&luts, &slice, &clouds, &panorama, &cloud_mix, &sprites),
            [&cloud_uniforms, &meter.light],
            &views,
            &cloud_sampler,
        );
        let features = ShaderFeatures::for_scene(&resolved);
        let mut renderer = Self {
            ctx: ctx.clone(),
            target,
            luts,
            clouds,
            layout,
            module,
            pipeline_layout,
            pipelines: HashMap::new(),
            features,
            group,
            slice,
            meter,
            panorama,
            cloud_mix,
            sprites,
            lighting,
            aerial,
            terms: Terms::ALL,
            views,
            frame: 0,
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            cloud_uniforms,
            cloud_sampler,
            params: params.clone(),
            prepared: false,
            light: SceneLight::geometry(&resolved),
            resolved,
            time: 0.0,
            choice: None,
            table: None,
            receipts: Receipts::default(),
            lighting_key: None,
            lighting_turn: 0,
            scene_generation: 0,
            mix_key: None,
            mix_row: 0,
        };
        renderer.compile(features, features.dome_halves(&renderer.resolved))?;
        Ok(renderer)
    }

    fn make_group(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        (luts, slice, clouds, panorama, cloud_mix, sprites): (
            &LutBaker,
            &SkySlicePass,
            &CloudBaker,
            &Panorama,
            &CloudMix,
            &Sprites,
        ),
        [cloud_uniforms, light]: [&wgpu::Buffer; 2],
        views: &ViewRing,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        let slice_view = slice.texture().create_view(&Default::default());
        let cloud_view = clouds.texture().create_view(&Default::default());
        let [radiance_view, extinction_view] =
            [&panorama.radiance, &panorama.extinction].map(|t| t.create_view(&Default::default()));
        let mix_view = cloud_mix.texture.create_view(&Default::default());
        let stars_view = sprites.table.create_view(&Default::default());
        let resources = [
            ("atmosphere", luts.uniforms().as_entire_binding()),
            ("sky_slice", wgpu::BindingResource::TextureView(&slice_view)),
            (
                "cloud_layers",
                wgpu::BindingResource::TextureView(&cloud_view),
            ),
            ("cloud", cloud_uniforms.as_entire_binding()),
            ("frame", views.binding()),
            ("cloud_sampler", wgpu::BindingResource::Sampler(sampler)),
            ("light", light.as_entire_binding()),
            (
                "panorama_radiance",
                wgpu::BindingResource::TextureView(&radiance_view),
            ),
            ("cloud_mix", wgpu::BindingResource::TextureView(&mix_view)),
            (
                "panorama_extinction",
                wgpu::BindingResource::TextureView(&extinction_view),
            ),
            (
                "star_table",
                wgpu::BindingResource::TextureView(&stars_view),
            ),
        ];
        DOME_BINDINGS.group(&ctx.device, layout, &resources)
    }

    fn regroup(&mut self) {
        self.group = Self::make_group(
            &self.ctx,
            &self.layout,
            (
                &self.luts,
                &self.slice,
                &self.clouds,
                &self.panorama,
                &self.cloud_mix,
                &self.sprites,
            ),
            [&self.cloud_uniforms, &self.meter.light],
            &self.views,
            &self.cloud_sampler,
        );
    }

    /// Compiles the pipelines for the scene's terms `features` if they are new: the dome's two
    /// halves' (`dome`), the sprites' where there are any, and the compute passes'.
    fn compile(
        &mut self,
        features: ShaderFeatures,
        dome: [ShaderFeatures; 2],
    ) -> Result<(), Error> {
        for f in dome {
            if !self.pipelines.contains_key(&f) {
                let pipeline = sky_dome::pipeline(
                    &self.ctx,
                    (&self.module, &self.pipeline_layout),
                    &self.target,
                    f,
                )?;
                self.pipelines.insert(f, pipeline);
            }
        }
        if features.sprites() {
            self.sprites.prepare(&self.ctx, &self.target, features)?;
        }
        let build = compute_main(&self.ctx, "sky meter");
        self.meter.variants.prepare(&self.ctx, features, &build)?;
        self.lighting.prepare(&self.ctx, features)?;
        self.aerial.prepare(&self.ctx, self.luts.settings())?;
        self.panorama.prepare(&self.ctx, features)
    }

    /// Uses `table` (the `bench.json` of a `skydome bench` run on the host's adapter) to resolve
    /// [`Quality::Auto`](crate::quality::Quality::Auto), instead of the shipped table (a software rasteriser's costs).
    pub fn set_quality_table(&mut self, table: BenchTable) {
        self.table = Some(table);
        // The next prepare chooses again.
        self.prepared = false;
    }

    /// Records into `encoder` what this frame's `params` need, once per frame before the views
    /// are drawn: the LUTs re-baked only if the atmosphere (or the LUT settings) changed — and
    /// of the physical tier's passes only those that depend on what changed —, the clouds only
    /// if their noise changed, the sky slice and the light meter if anything changed. `time`
    /// (s) scrolls the clouds and picks the dither pattern. It writes uniforms (applied at the
    /// host's next submit) but never submits or waits; a new set of shader terms compiles a
    /// pipeline (once per combination, kept). Invalid `params` record nothing and return an
    /// error naming the field.
    ///
    /// A bake counts as done only once the GPU has run it: each prepare that bakes records a
    /// receipt, and a later prepare that finds one came back unrun (its frame was rejected, or
    /// its encoder never submitted) bakes everything again, as after [`Self::invalidate`]. A
    /// lost device is [`Error::DeviceLost`].
    pub fn prepare(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        params: &SkyParams,
        time: f64,
    ) -> Result<UpdateReport, Error> {
        self.ctx.alive("preparing the sky")?;
        match self.receipts.check() {
            Verdict::Fine => {}
            Verdict::Missed => self.invalidate(),
            Verdict::Failed => {
                self.ctx.alive("preparing the sky")?;
                self.invalidate();
            }
        }
        self.views.clear();
        self.frame += 1;
        self.time = time;
        let mut report = UpdateReport::default();
        if !self.prepared || self.params != *params {
            report = self.apply(encoder, params)?;
        }
        let c = CloudParams::new(&self.resolved.clouds, time);
        self.ctx
            .queue
            .write_buffer(&self.cloud_uniforms, 0, bytemuck::bytes_of(&c));
        // The mix follows the layers: whole for a new scene or a jump in time, a band of rows a
        // frame while they drift slowly, nothing while they stand still.
        let mut mixed_whole = false;
        let offsets = if self.features.clouds {
            let layers = self.resolved.clouds.noise.layers();
            layer_offsets(&layers, self.resolved.clouds.wind_speed, time)
        } else {
            Vec::new()
        };
        let size = self.clouds.texture().height();
        if self.features.clouds && self.features.premixed_clouds {
            let key = (self.scene_generation, self.clouds.generation());
            // Some(rows): re-mix (None: the whole); None: nothing to do.
            let remix = match &self.mix_key {
                Some((k, last)) if *k == key => {
                    match remixed_rows(drift(last, &offsets, size), size) {
                        Some(0) => None,
                        Some(rows) => {
                            let first = self.mix_row;
                            self.mix_row = (first + rows) % size;
                            Some(Some((first, rows)))
                        }
                        None => Some(None),
                    }
                }
                _ => Some(None),
            };
            if let Some(rows) = remix {
                mixed_whole = rows.is_none();
                if mixed_whole {
                    self.mix_row = 0;
                }
                self.cloud_mix.record(encoder, rows);
            }
            self.mix_key = Some((key, offsets.clone()));
        }
        // The probe measures the sky as the dome draws it: it runs again only when that
        // changed, as the bakes do. A new scene is measured whole; while only visible clouds
        // drift, a quarter of its rows at a turn, once they moved LIGHTING_STEP texels since
        // the last (each row at most LIGHTING_SPREAD turns old).
        let mut probed = false;
        // Some(whether the scene is the one measured last): the probe runs.
        let due = match &self.lighting_key {
            Some((scene, last)) if *scene == self.scene_generation => {
                (drift(last, &offsets, size) >= LIGHTING_STEP).then_some(true)
            }
            _ => Some(false),
        };
        if let (true, Some(same_scene)) = (self.terms.lighting, due) {
            self.lighting_key = Some((self.scene_generation, offsets));
            let rows = if same_scene {
                let (share, turn) = (LIGHTING_ROWS / LIGHTING_SPREAD, self.lighting_turn);
                self.lighting_turn = (turn + 1) % LIGHTING_SPREAD;
                turn * share..(turn + 1) * share
            } else {
                self.lighting_turn = 0;
                0..LIGHTING_ROWS
            };
            // The probe takes the ring's first slot: a frame for every direction.
            let f = FrameParams::new(
                &self.resolved,
                &self.light,
                &SkyView::EVERYWHERE,
                Output::Linear,
                0,
            );
            let offset = self.views.push(&self.ctx, f, Vec::new());
            let dome = (&self.group, offset as u32);
            self.lighting
                .record(&self.ctx, encoder, dome, self.features, rows);
            // A measure of a new scene counts once it ran; the drift's shares heal by themselves.
            probed = !same_scene;
        }
        if report.luts_baked || report.clouds_baked || report.air_baked || probed || mixed_whole {
            self.receipts.record(&self.ctx.device, encoder);
        }
        Ok(report)
    }

    /// Makes the next [`Self::prepare`] bake everything again (the LUTs, the clouds and the
    /// air), whatever its parameters: after the host lost or discarded a frame that carried a
    /// bake, or restored textures it cannot vouch for. `prepare` does this by itself when a
    /// bake's receipt comes back unrun.
    pub fn invalidate(&mut self) {
        self.luts.invalidate();
        self.clouds.invalidate();
        self.prepared = false;
        self.lighting_key = None;
        self.mix_key = None;
    }

    /// [`Self::prepare`] for new parameters.
    fn apply(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        params: &SkyParams,
    ) -> Result<UpdateReport, Error> {
        let table = match &self.table {
            Some(t) => t,
            None => shipped_table()?,
        };
        let current = self.choice.is_some().then(|| *self.luts.settings());
        let (resolved, choice) = resolve_quality(params, table, current.as_ref())?;
        resolved
            .atmosphere
            .validate()
            .map_err(|e| e.within("atmosphere"))?;
        resolved.render.validate()?;
        resolved.validate_positions()?;
        resolved.clouds.validate(self.ctx.max_texture_dimension())?;
        let filterable = resolved.clouds.noise.format != crate::format::StorageFormat::Rgba32Float
            || self
                .ctx
                .device
                .features()
                .contains(wgpu::Features::FLOAT32_FILTERABLE);
        if !filterable {
            return Err(Error::Unsupported {
                adapter: self.ctx.describe(),
                missing: "filtering of rgba32float textures, which clouds.noise.format = \"rgba32float\" \
                          needs in the renderer: use \"rgba16float\""
                    .into(),
            });
        }
        let features = ShaderFeatures::for_scene(&resolved).with_terms(self.terms);
        self.compile(features, features.dome_halves(&resolved))?;
        // The bakers key their own passes; a new LUT baker, cloud texture, panorama size or
        // aerial volume is a reallocation the graph carries to whoever binds them.
        let new_luts = *self.luts.settings() != resolved.render.lut;
        if new_luts {
            self.luts = LutBaker::new(&self.ctx, resolved.render.lut)?;
        }
        let medium = self.luts.medium_generation();
        let clouds_texture = self.clouds.texture().clone();
        let luts_baked = self.luts.record(encoder, &resolved.atmosphere)?;
        let clouds_baked = self.clouds.record(encoder, &resolved.clouds.noise)?;
        let resized = self
            .panorama
            .resize(&self.ctx, resolved.render.lut.panorama);
        let changed = changed_keys(self.prepared.then_some(&self.resolved), &resolved)
            .with_if(Node::Luts, luts_baked)
            .with_if(Node::Clouds, clouds_baked);
        let reallocated = Nodes::default()
            .with_if(Node::Luts, new_luts)
            .with_if(Node::Clouds, *self.clouds.texture() != clouds_texture)
            .with_if(Node::Panorama, resized)
            .with_if(
                Node::Aerial,
                self.resolved.render.aerial != resolved.render.aerial,
            );
        let plan = plan(changed, reallocated);
        self.features = features;
        self.light = SceneLight::geometry(&resolved);
        for pass in &GRAPH {
            if plan.rebind.has(pass.node) {
                self.rebind(pass.node, &resolved);
            }
            if plan.run.has(pass.node) {
                self.record_air(pass.node, encoder, &resolved);
            }
        }
        let report = UpdateReport {
            luts_baked,
            medium_baked: self.luts.medium_generation() != medium,
            clouds_baked,
            air_baked: plan.run.has(Node::Slice),
        };
        self.params = params.clone();
        self.prepared = true;
        self.scene_generation += 1;
        self.resolved = resolved;
        self.choice = choice;
        Ok(report)
    }

    /// Re-targets `node`'s bind groups at the resources they hold (the graph's `binds`).
    fn rebind(&mut self, node: Node, resolved: &SkyParams) {
        let ctx = &self.ctx;
        match node {
            Node::Luts | Node::Clouds => {}
            Node::Slice => self.slice.rebind(ctx, &self.luts),
            Node::Meter => self.meter.rebind(ctx, &self.luts, &self.slice),
            Node::Panorama => {
                let light = &self.meter.light;
                let slice = self.slice.texture();
                self.panorama
                    .rebind(ctx, self.luts.uniforms(), slice, light);
            }
            Node::Aerial => {
                let settings = resolved.render.aerial;
                self.aerial
                    .rebind(ctx, settings, &self.luts, &self.meter.light);
            }
            Node::CloudMix => {
                let bound = (&self.cloud_uniforms, &self.cloud_sampler);
                self.cloud_mix.rebind(ctx, self.clouds.texture(), bound);
            }
            Node::Dome => self.regroup(),
        }
    }

    /// Records `node` into `encoder` for the scene `resolved`, where the air's passes run in a
    /// prepare (the bakers recorded theirs; the mix and the dome follow the frame).
    fn record_air(&self, node: Node, encoder: &mut wgpu::CommandEncoder, resolved: &SkyParams) {
        let (ctx, light, features) = (&self.ctx, &self.light, self.features);
        match node {
            // The sun and the moon may have moved: a 1-row pass, not a re-bake.
            Node::Slice => {
                let view_size = self.luts.settings().view_size;
                self.slice
                    .record(ctx, encoder, light.sun, light.moon.0, view_size);
            }
            Node::Meter => {
                let meter = MeterParams::new(resolved, light);
                self.meter.record(ctx, encoder, &meter, features);
            }
            // The air for every direction, after the meter whose lights and exposure it reads.
            Node::Panorama => {
                let scene =
                    FrameParams::new(resolved, light, &SkyView::EVERYWHERE, Output::Linear, 0);
                self.panorama.record(ctx, encoder, &scene, features);
            }
            Node::Aerial => self.aerial.record(ctx, encoder, resolved, light),
            Node::Luts | Node::Clouds | Node::CloudMix | Node::Dome => {}
        }
    }

    /// Prepares `view` (the host's camera: [`SkyView::from_host`], or a [`crate::Camera`]
    /// `.into()`) for this frame: writes its uniforms into a slot of its own (applied at the
    /// host's next submit), so any number of views share one frame. Call it after this frame's
    /// [`Self::prepare`], once per view, then [`Self::draw`] with what it returns. A view that
    /// cannot be drawn ([`SkyView::validate`]: a viewport of zero size, a matrix that is not
    /// finite) or a call before any prepare writes nothing and returns [`Error::Param`] or
    /// [`Error::Usage`].
    pub fn prepare_view(&mut self, view: &SkyView) -> Result<PreparedView, Error> {
        self.ctx.alive("preparing a view of the sky")?;
        view.validate()?;
        if !self.prepared {
            return Err(Error::Usage {
                what: "SkyRenderer::prepare_view".into(),
                detail: "called before any prepare: record SkyRenderer::prepare into the \
                         frame's encoder first"
                    .into(),
            });
        }
        if self.views.is_full() {
            self.views.grow(&self.ctx);
            self.regroup();
        }
        let output = Output::for_format(self.target.format);
        let frame = (self.time * 60.0).rem_euclid(f64::from(u32::MAX)) as u32;
        let mut f = FrameParams::new(&self.resolved, &self.light, view, output, frame);
        f.far_depth = if self.target.reverse_z { 0.0 } else { 1.0 };
        f.linear_max = largest_value(self.target.format);
        let atm = &self.resolved.atmosphere;
        let horizon = crate::model::geometry::viewer_horizon(atm);
        let icrs_from_enu = self.resolved.enu_from_icrs.transpose();
        let sprites = sprites::visible(self.features, view, icrs_from_enu, horizon);
        let offset = self.views.push(&self.ctx, f, sprites);
        Ok(PreparedView {
            offset: offset as u32,
            frame: self.frame,
        })
    }

    /// Draws the dome into `pass` for a view [`Self::prepare_view`] prepared this frame. It
    /// only records: it writes nothing and allocates nothing. `target` describes the pass (its
    /// colour and depth formats, depth direction and samples); it must be the [`SkyTarget`] the
    /// renderer was created for. A pass that does not match, or a view not prepared by this
    /// renderer for this frame, records nothing and returns [`Error::Usage`] naming what is wrong.
    pub fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        target: &SkyTarget,
        view: &PreparedView,
    ) -> Result<(), Error> {
        self.ctx.alive("drawing the sky")?;
        self.check_target(target)?;
        // The slot check also refuses a view another renderer prepared beyond this one's slots.
        if view.frame != self.frame || u64::from(view.offset) >= self.views.filled() {
            return Err(Error::Usage {
                what: "SkyRenderer::draw".into(),
                detail: "the view was not prepared by this renderer for this frame: call \
                         SkyRenderer::prepare_view again after this frame's prepare"
                    .into(),
            });
        }
        // A prepared view implies a prepare, which compiled the pipelines.
        let missing = || Error::Usage {
            what: "SkyRenderer::draw".into(),
            detail: "no pipeline for this frame's terms: call SkyRenderer::prepare first".into(),
        };
        let [upper, lower] = self.features.dome_halves(&self.resolved);
        let (Some(upper), Some(lower)) = (self.pipelines.get(&upper), self.pipelines.get(&lower))
        else {
            return Err(missing());
        };
        let sprites = match self.features.sprites() {
            true => Some(self.sprites.pipeline(self.features).ok_or_else(missing)?),
            false => None,
        };
        pass.set_bind_group(0, &self.group, &[view.offset]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        // The upper hemisphere's triangles come first in the mesh, then the lower's: two draws,
        // so the pixels below the horizon run a pipeline without the clouds (a software
        // rasteriser pays for every term on every pixel, whatever the branches say).
        let half = self.index_count / 2;
        pass.set_pipeline(upper);
        pass.draw_indexed(0..half, 0, 0..1);
        pass.set_pipeline(lower);
        pass.draw_indexed(half..self.index_count, 0, 0..1);
        // Then the sprites over both: the disks, the planets, the stars of the sky's cells in
        // view.
        if let Some(pipeline) = sprites {
            let ranges = self.views.sprites(u64::from(view.offset));
            self.sprites.draw(pass, pipeline, ranges);
        }
        Ok(())
    }

    /// `target` against the setup, field by field (wgpu would reject the draw in the host's
    /// pass, naming only the pipeline).
    fn check_target(&self, target: &SkyTarget) -> Result<(), Error> {
        let setup = &self.target;
        let mismatch = |field: &str, pass: String, ours: String| Error::Usage {
            what: format!("SkyRenderer::draw: the pass's {field}"),
            detail: format!(
                "is {pass}, but the sky was set up for {ours}: create the SkyRenderer with the \
                 pass's SkyTarget"
            ),
        };
        if target.format != setup.format {
            let [a, b] = [target.format, setup.format].map(|f| format!("{f:?}"));
            return Err(mismatch("colour format (SkyTarget::format)", a, b));
        }
        if target.depth_format != setup.depth_format {
            let [a, b] = [target.depth_format, setup.depth_format].map(|f| match f {
                Some(f) => format!("{f:?}"),
                None => "no depth".into(),
            });
            return Err(mismatch("depth format (SkyTarget::depth_format)", a, b));
        }
        if setup.depth_format.is_some() && target.reverse_z != setup.reverse_z {
            let [a, b] = [target.reverse_z, setup.reverse_z].map(|r| {
                if r {
                    "reverse Z (far at 0)"
                } else {
                    "standard Z (far at 1)"
                }
                .to_string()
            });
            return Err(mismatch("depth direction (SkyTarget::reverse_z)", a, b));
        }
        if target.sample_count != setup.sample_count {
            let [a, b] = [target.sample_count, setup.sample_count].map(|n| format!("{n} samples"));
            return Err(mismatch("sample count (SkyTarget::sample_count)", a, b));
        }
        Ok(())
    }

    /// The light the sky gives the host's scene this frame (`SkyLighting` of
    /// [`crate::frame::lighting`], 240 bytes, in the exposed unit of the dome's HDR pixels): the sky's
    /// irradiance on any normal as spherical harmonics (clouds included), the sun's and the
    /// moon's irradiance at the viewer with their directions, and the exposure, written by
    /// [`Self::prepare`]'s light probe. Bind it as a uniform (`#include
    /// "common/lighting.wgsl"`, `sky_irradiance(lighting, normal)`), or copy it (`COPY_SRC`) to
    /// read it back. The buffer lives as long as the renderer: a bind group made once stays
    /// valid.
    #[must_use]
    pub fn lighting_buffer(&self) -> &wgpu::Buffer {
        self.lighting.buffer()
    }

    /// The bind group a host's shader reads the aerial perspective through (`#include
    /// "common/aerial.wgsl"`, `apply_aerial_perspective`): the volume's uniforms (binding 0,
    /// `AerialParams`), its in-scattering and transmittance textures (1, 2) and a filtering
    /// sampler (3), re-baked by [`Self::prepare`] when the sky changes. Its layout is
    /// [`Self::aerial_bind_group_layout`]. The group stays valid until a prepare changes
    /// `render.aerial.size` or `render.aerial.slices` (the volume is then reallocated): take it
    /// again after such a change, or every frame.
    #[must_use]
    pub fn aerial_bind_group(&self) -> &wgpu::BindGroup {
        self.aerial.host().1
    }

    /// The layout of [`Self::aerial_bind_group`], for the host's pipeline layout.
    #[must_use]
    pub fn aerial_bind_group_layout(&self) -> &wgpu::BindGroupLayout {
        self.aerial.host().0
    }

    /// Records a copy of [`Self::lighting_buffer`] into `encoder` (after this frame's
    /// [`Self::prepare`]); `.read()` it after the submit for the values on the CPU, without
    /// waiting.
    pub fn copy_lighting(
        &self,
        encoder: &mut wgpu::CommandEncoder,
    ) -> crate::frame::lighting::LightingReadback {
        crate::frame::lighting::LightingReadback::record(
            &self.ctx.device,
            encoder,
            self.lighting.buffer(),
        )
    }

    /// What [`Quality::Auto`](crate::quality::Quality::Auto) chose for the last prepare, and why (`None` for a fixed quality).
    #[must_use]
    pub fn quality_choice(&self) -> Option<&Choice> {
        self.choice.as_ref()
    }

    /// The parameters last prepared, or those it was created for.
    #[must_use]
    pub fn params(&self) -> &SkyParams {
        &self.params
    }

    /// The target it draws into.
    #[must_use]
    pub fn target(&self) -> SkyTarget {
        self.target
    }
}
