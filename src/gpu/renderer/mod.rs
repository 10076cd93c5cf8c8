//! The renderer: uploads a volume once, then per frame runs the passes a scene needs (light
//! volume, march), reads the image back and keeps the GPU time of every pass.

use crate::error::{Error, Result};
use crate::gpu::passes::bindings::{barrier_between, Usage};
use crate::gpu::passes::light_sweep::LightSweepPass;
use crate::gpu::passes::light_volume::LightVolumePass;
use crate::gpu::passes::march::{MarchInputs, MarchPass};
use crate::gpu::passes::params::{gpu_params, Features, LightGrid, LightKey};
use crate::gpu::vk::commands::one_shot;
use crate::gpu::vk::memory::{Buffer, Image, Sampler};
use crate::gpu::vk::profiler::{PassTiming, Profiler};
use crate::gpu::vk::Context;
use crate::io::trace::{Submission, Trace};
use crate::model::scene::{LightFormat, LightMethod, Scene};
use crate::model::volume::Volume;
use ash::vk;
use density::DensityFormat;
use gpu_allocator::MemoryLocation;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;
use transfer::{check_memory, copy_to_buffer, counter_buffer, floats, require_format, words};

pub mod density;
mod scatter;
mod timeline;
mod transfer;
pub use transfer::device_limits;

/// A rendered frame: linear RGBA, row 0 at the top, and the GPU time of each pass.
#[derive(Clone, Debug)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// `width * height * 4` floats: linear RGB and alpha = 1 − camera transmittance.
    pub rgba: Vec<f32>,
    pub timings: Vec<PassTiming>,
    /// Samples taken, when the renderer counts them (see [`Renderer::set_count_samples`]).
    pub samples: Option<SampleCounts>,
}

/// Density samples taken by each kind of ray in one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct SampleCounts {
    /// Primary-ray samples (empty bricks skipped are not counted).
    pub primary: u64,
    /// Naive shadow-ray samples taken from primary samples.
    pub shadow: u64,
    /// Samples taken by the light pass while filling the light volume.
    pub light_volume: u64,
}

impl Frame {
    /// The frame's pixels, for [`crate::io::output`].
    pub fn pixels(&self) -> crate::io::output::Pixels<'_> {
        crate::io::output::Pixels {
            width: self.width,
            height: self.height,
            rgba: &self.rgba,
        }
    }

    /// Sum of the passes' GPU times.
    pub fn total_gpu_ms(&self) -> f64 {
        self.timings.iter().map(|t| t.gpu_ms).sum()
    }

    /// Linear RGB of pixel (x, y).
    pub fn rgb(&self, x: u32, y: u32) -> [f32; 3] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2]]
    }
}

/// Owns the uploaded density, the cached light volume and the compiled passes.
pub struct Renderer {
    ctx: Arc<Context>,
    sampler: Sampler,
    density: Image,
    density_format: DensityFormat,
    placeholder_light: Image,
    /// The cached light volume, its key and the shear's threads (one per column).
    light: Option<(LightKey, Image, [u32; 2])>,
    light_passes: HashMap<(Features, LightMethod), LightVolumePass>,
    sweep_passes: HashMap<Features, LightSweepPass>,
    march_passes: HashMap<Features, MarchPass>,
    profiler: Profiler,
    light_passes_run: u32,
    /// The volume's size, and its bricks holding density (the occupancy less the crust).
    dims: [usize; 3],
    density_bricks: crate::gpu::occupancy::Occupancy,
    occupancy: Option<(crate::model::scene::Crust, Buffer)>,
    /// The last two frames' images (linear RGBA32F, TRANSFER_SRC_OPTIMAL): the newest for
    /// presenting by blit, the one before it while a present may still be reading it.
    kept_frames: std::collections::VecDeque<Image>,
    count_samples: bool,
    /// The timeline every frame is recorded into, when one is being recorded.
    trace: Option<Trace>,
    /// The density upload, chunk by chunk: when staging began, and its submission.
    upload: Vec<density::Staged>,
    /// The occlusion and multiple-scattering volumes and their passes.
    scatter: scatter::ScatterVolumes,
}

impl Renderer {
    /// Uploads `volume` to the device as f32; refuses volumes beyond the device's limits first.
    pub fn new(ctx: &Arc<Context>, volume: &Volume) -> Result<Self> {
        Renderer::with_density(ctx, volume, DensityFormat::F32)
    }

    /// Uploads `volume` stored as `format` (resolve `auto` first with [`density::resolve`]).
    pub fn with_density(
        ctx: &Arc<Context>,
        volume: &Volume,
        format: DensityFormat,
    ) -> Result<Self> {
        Renderer::with_density_staging(ctx, volume, format, density::STAGING_BYTES)
    }

    /// [`Renderer::with_density`] through at most `staging_bytes` of host staging at a time.
    pub fn with_density_staging(
        ctx: &Arc<Context>,
        volume: &Volume,
        format: DensityFormat,
        staging_bytes: u64,
    ) -> Result<Self> {
        let (density, format) = density::create_image(ctx, volume, format)?;
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let one = vk::Extent3D {
            width: 1,
            height: 1,
            depth: 1,
        };
        let placeholder_light = Image::new(
            ctx,
            "light volume placeholder",
            one,
            vk::Format::R16_SFLOAT,
            true,
            usage,
        )?;
        let mut profiler = Profiler::new(ctx, 6)?;
        let images = (&density, &placeholder_light);
        let upload = density::upload(ctx, volume, format, images, &mut profiler, staging_bytes)?;
        Ok(Renderer {
            ctx: Arc::clone(ctx),
            sampler: Sampler::linear_clamp(ctx, "trilinear clamp")?,
            density,
            density_format: format,
            placeholder_light,
            light: None,
            light_passes: HashMap::new(),
            sweep_passes: HashMap::new(),
            march_passes: HashMap::new(),
            profiler,
            light_passes_run: 0,
            dims: volume.dims,
            density_bricks: crate::gpu::occupancy::density_bricks(volume),
            occupancy: None,
            kept_frames: std::collections::VecDeque::new(),
            count_samples: false,
            trace: None,
            upload,
            scatter: scatter::ScatterVolumes::default(),
        })
    }

    /// The format the density volume is stored in.
    pub fn density_format(&self) -> DensityFormat {
        self.density_format
    }

    /// Count the samples every ray takes (a little extra work per pixel) into [`Frame::samples`].
    pub fn set_count_samples(&mut self, on: bool) {
        self.count_samples = on;
    }

    /// Forgets the cached light volume, so that the next frame runs its light pass (to time it).
    pub fn invalidate_light(&mut self) {
        self.light = None;
        self.scatter.invalidate();
    }

    /// The image the last frame was rendered into (linear RGBA32F, in TRANSFER_SRC_OPTIMAL
    /// layout, its writes visible to transfers): a presenter may blit it into a swapchain
    /// image. It stays valid until the second render after this one.
    pub fn last_frame_image(&self) -> Option<&Image> {
        self.kept_frames.back()
    }

    /// How many times a light pass has run (a cached light volume is reused, not rerun).
    pub fn light_passes_run(&self) -> u32 {
        self.light_passes_run
    }

    /// Renders one frame of `scene` (which must be valid) with the uploaded volume.
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        let frame_started = Instant::now();
        scene.validate()?;
        let (width, height) = (scene.image.width, scene.image.height);
        let ctx = Arc::clone(&self.ctx);
        let max2 = ctx.properties.limits.max_image_dimension2_d;
        if width > max2 || height > max2 {
            return Err(Error::DeviceLimit {
                what: format!("image of {width}x{height} pixels"),
                detail: format!("{} allows 2D images up to {max2} per side", ctx.device_name),
            });
        }
        let mut features = Features::of(scene);
        features.count_samples = self.count_samples;
        let params = gpu_params(scene);
        let mut ubo = Buffer::new(
            &ctx,
            "params",
            std::mem::size_of_val(&params) as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        ubo.write(params.as_bytes())?;
        let pixel_bytes = 16 * u64::from(width) * u64::from(height);
        check_memory(&ctx, "output image", 2 * pixel_bytes)?;
        let target = Image::new(
            &ctx,
            "frame",
            vk::Extent3D {
                width,
                height,
                depth: 1,
            },
            vk::Format::R32G32B32A32_SFLOAT,
            false,
            vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC,
        )?;
        let readback = Buffer::new(
            &ctx,
            "frame readback",
            pixel_bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        // Without counting, the shaders never touch the counters: one word fills the slot.
        let rows = if self.count_samples {
            2 * height as usize
        } else {
            1
        };
        let counters = counter_buffer(&ctx, "march sample counters", rows)?;
        let out = FrameBuffers {
            target,
            readback,
            counters,
        };
        let run_light = features.needs_light_volume() && self.prepare_light(scene)?;
        self.prepare_occupancy(&scene.crust)?;
        let light_counters = counter_buffer(
            &ctx,
            "light sample counters",
            scene.render.light_res as usize,
        )?;
        self.ensure_passes(&features, scene.light_method())?;
        if run_light && scene.light_method() == LightMethod::Sweep {
            self.ensure_sweep(&features, scene.render.light_res)?;
        }
        let scatter_runs = self.scatter.prepare(&ctx, scene, &features)?;
        let submitted = Instant::now();
        one_shot(&ctx, |cmd| {
            self.profiler.reset(cmd);
            if run_light {
                self.record_light(cmd, &features, ubo.handle, &light_counters);
            }
            self.record_scatter(cmd, &features, scatter_runs, ubo.handle);
            self.record_march(cmd, &features, ubo.handle, &out);
            Ok(())
        })?;
        let signalled = Instant::now();
        if run_light {
            self.light_passes_run += 1;
        }
        let rgba = floats(&out.readback.read()?);
        let samples = if self.count_samples {
            let rows = words(&out.counters.read()?);
            let slices = words(&light_counters.read()?);
            Some(SampleCounts {
                primary: rows.iter().step_by(2).sum(),
                shadow: rows.iter().skip(1).step_by(2).sum(),
                light_volume: if run_light { slices.iter().sum() } else { 0 },
            })
        } else {
            None
        };
        self.kept_frames.push_back(out.target);
        while self.kept_frames.len() > 2 {
            self.kept_frames.pop_front();
        }
        let timings = self.profiler.results()?;
        if let Some(trace) = &mut self.trace {
            let sub = Submission {
                started: submitted,
                signalled,
                spans: self.profiler.spans()?,
            };
            let args = timeline::settings(scene, &ctx.device_name);
            trace.frame(frame_started, &sub, Instant::now(), args);
        }
        Ok(Frame {
            width,
            height,
            rgba,
            timings,
            samples,
        })
    }

    /// Builds (or reuses) the occupancy grid for the volume with `crust`.
    fn prepare_occupancy(&mut self, crust: &crate::model::scene::Crust) -> Result<()> {
        if self.occupancy.as_ref().is_some_and(|(c, _)| c == crust) {
            return Ok(());
        }
        let grid = crate::gpu::occupancy::with_crust(&self.density_bricks, self.dims, crust);
        let bytes: Vec<u8> = grid.flags.iter().flat_map(|f| f.to_le_bytes()).collect();
        let mut buffer = Buffer::new(
            &self.ctx,
            "occupancy bricks",
            bytes.len() as u64,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        buffer.write(&bytes)?;
        self.occupancy = Some((crust.clone(), buffer));
        Ok(())
    }

    /// Makes sure a light volume for `scene` exists; true when the light pass must run.
    fn prepare_light(&mut self, scene: &Scene) -> Result<bool> {
        let r = &scene.render;
        let key = LightKey::of(scene);
        if self.light.as_ref().is_some_and(|(k, _, _)| *k == key) {
            return Ok(false);
        }
        self.light = None;
        let format = match r.light_format {
            LightFormat::R16f => vk::Format::R16_SFLOAT,
            LightFormat::R32f => vk::Format::R32_SFLOAT,
        };
        let texel = r.light_format.texel_bytes();
        // The shear's grids are wider across the light than the volume.
        let grid = LightGrid::of(scene);
        let dims = grid.extent();
        let max3 = self.ctx.properties.limits.max_image_dimension3_d;
        if dims.iter().any(|&d| d > max3) {
            return Err(Error::DeviceLimit {
                what: format!("light volume of {}x{}x{}", dims[0], dims[1], dims[2]),
                detail: format!(
                    "{} allows 3D images up to {max3} per axis; lower --light-res",
                    self.ctx.device_name
                ),
            });
        }
        let texels: u64 = dims.iter().map(|&d| u64::from(d)).product();
        check_memory(&self.ctx, "light volume", texel * texels)?;
        require_format(
            &self.ctx,
            format,
            vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR,
            "the light volume (storage and linear filtering)",
        )?;
        let extent = vk::Extent3D {
            width: dims[0],
            height: dims[1],
            depth: dims[2],
        };
        let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
        let image = Image::new(&self.ctx, "light volume", extent, format, true, usage)?;
        self.light = Some((key, image, grid.columns()));
        Ok(true)
    }

    fn ensure_passes(&mut self, features: &Features, method: LightMethod) -> Result<()> {
        let key = (*features, method);
        if features.needs_light_volume()
            && method != LightMethod::Sweep
            && !self.light_passes.contains_key(&key)
        {
            self.light_passes
                .insert(key, LightVolumePass::new(&self.ctx, features, method)?);
        }
        if !self.march_passes.contains_key(features) {
            self.march_passes
                .insert(*features, MarchPass::new(&self.ctx, features)?);
        }
        Ok(())
    }

    fn ensure_sweep(&mut self, features: &Features, n: u32) -> Result<()> {
        if !self.sweep_passes.contains_key(features) {
            self.sweep_passes
                .insert(*features, LightSweepPass::new(&self.ctx, features)?);
        }
        match self.sweep_passes.get_mut(features) {
            Some(pass) => pass.prepare(n),
            None => Ok(()),
        }
    }

    fn record_light(
        &mut self,
        cmd: vk::CommandBuffer,
        features: &Features,
        ubo: vk::Buffer,
        counters: &Buffer,
    ) {
        let (ctx, density, sampler) = (&self.ctx, &self.density, &self.sampler);
        let (Some((key, light, columns)), Some((_, occupancy))) = (&self.light, &self.occupancy)
        else {
            return;
        };
        if key.method() == LightMethod::Sweep {
            let Some(pass) = self.sweep_passes.get(features) else {
                return;
            };
            self.profiler.pass(cmd, "light_sweep", |cmd| {
                pass.record(
                    ctx,
                    cmd,
                    ubo,
                    (density, sampler),
                    light,
                    (occupancy, counters),
                )
            });
            return;
        }
        let method = key.method();
        let Some(pass) = self.light_passes.get(&(*features, method)) else {
            return;
        };
        self.profiler
            .pass(cmd, crate::gpu::passes::light_pass_name(method), |cmd| {
                pass.record(
                    ctx,
                    cmd,
                    ubo,
                    (density, sampler),
                    (light, *columns),
                    (occupancy, counters),
                )
            });
    }

    fn record_scatter(
        &mut self,
        cmd: vk::CommandBuffer,
        features: &Features,
        runs: scatter::ScatterRuns,
        ubo: vk::Buffer,
    ) {
        let Some((_, occupancy)) = &self.occupancy else {
            return;
        };
        let light = match (&self.light, features.needs_light_volume()) {
            (Some((_, image, _)), true) => image,
            _ => &self.placeholder_light,
        };
        let shared = (light, occupancy, &self.placeholder_light);
        let density = (&self.density, &self.sampler);
        let f = features;
        let p = &mut self.profiler;
        self.scatter
            .record(&self.ctx, cmd, p, f, runs, ubo, density, shared);
    }

    fn record_march(
        &mut self,
        cmd: vk::CommandBuffer,
        features: &Features,
        ubo: vk::Buffer,
        out: &FrameBuffers,
    ) {
        let (Some(pass), Some((_, occupancy))) = (self.march_passes.get(features), &self.occupancy)
        else {
            return;
        };
        let light = match (&self.light, features.needs_light_volume()) {
            (Some((_, image, _)), true) => image,
            _ => &self.placeholder_light,
        };
        let (ctx, density, sampler) = (&self.ctx, &self.density, &self.sampler);
        let inputs = MarchInputs {
            params: ubo,
            sampler,
            density,
            light,
            target: &out.target,
            occupancy,
            counters: &out.counters,
            occlusion: self.scatter.occlusion(features, &self.placeholder_light),
            scatter: self.scatter.scatter(features, &self.placeholder_light),
        };
        self.profiler
            .pass(cmd, "march", |cmd| pass.record(ctx, cmd, &inputs));
        self.profiler.copy(cmd, "readback copy", |cmd| {
            copy_to_buffer(ctx, cmd, &out.target, &out.readback)
        });
        // The host reads the sample counters after the fence.
        const COUNTERS: Usage = Usage::of(&crate::gpu::passes::abi::MARCH.slot("COUNTERS"));
        barrier_between(ctx, cmd, None, Some(COUNTERS), Usage::HostRead);
    }
}

/// What one frame writes: the image, its readback buffer and the march's sample counters.
struct FrameBuffers {
    target: Image,
    readback: Buffer,
    counters: Buffer,
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // Every submission was waited on; make sure before the resources go.
        let _ = self.ctx.wait_idle();
    }
}
