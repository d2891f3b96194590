//! A builder for scenes in Rust code.

use sph_kernels::KernelChoice;
use sph_kernels::math::Real;

use crate::SceneError;
use crate::scene::{
    Boundary, FluidBlock, FluidShape, Material, PeriodicDomain, PressureConfig, Scene,
    TimeStepConfig, Vec3, ViscosityConfig,
};

/// Builds a [`Scene`] step by step; [`SceneBuilder::build`] validates it.
///
/// ```
/// use sph_sim::{Material, Scene, Simulation};
///
/// let scene = Scene::builder("tiny-dam")
///     .particle_radius(0.025)
///     .material(Material::water())
///     .fluid_box("water", [0.0, 0.0, 0.0], [0.2, 0.4, 0.2])
///     .container([0.0, 0.0, 0.0], [0.6, 0.5, 0.2])
///     .end_time(0.05)
///     .build()?;
/// let mut sim = Simulation::new(&scene)?;
/// let mut frames = 0;
/// sim.run_until(scene.end_time, |_sim, _frame| {
///     frames += 1;
///     Ok(())
/// })?;
/// // Adaptive steps land on the frame times and on the end time.
/// assert!((sim.time() - 0.05).abs() < 1e-12);
/// assert_eq!(frames, 2); // t = 0 and t = 1/30 s
/// # Ok::<(), sph_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SceneBuilder {
    scene: Scene,
}

impl SceneBuilder {
    /// An empty scene with default solver settings, `r = 0.0125`, `end_time = 1`.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            scene: Scene {
                name: name.into(),
                description: String::new(),
                particle_radius: 0.0125,
                kernel: KernelChoice::WendlandC2,
                support_ratio: crate::scene::DEFAULT_SUPPORT_RATIO,
                gravity: [0.0, -9.81, 0.0],
                gravity_ramp: 0.0,
                periodic: None,
                domain: None,
                materials: Vec::new(),
                fluids: Vec::new(),
                boundaries: Vec::new(),
                pressure: PressureConfig::default(),
                viscosity: ViscosityConfig::default(),
                time_step: TimeStepConfig::default(),
                end_time: 1.0,
                fps: 30.0,
                reorder_interval: 20,
                boundary_correction: 0.25,
                max_speed: None,
                settle: None,
            },
        }
    }

    /// Description text.
    pub fn description(mut self, text: impl Into<String>) -> Self {
        self.scene.description = text.into();
        self
    }

    /// Particle radius `r` (m).
    pub fn particle_radius(mut self, r: Real) -> Self {
        self.scene.particle_radius = r;
        self
    }

    /// Kernel and support ratio `h / 2r`.
    pub fn kernel(mut self, kernel: KernelChoice, support_ratio: Real) -> Self {
        self.scene.kernel = kernel;
        self.scene.support_ratio = support_ratio;
        self
    }

    /// Gravity or body force per unit mass.
    pub fn gravity(mut self, g: Vec3) -> Self {
        self.scene.gravity = g;
        self
    }

    /// Ramp gravity up over `seconds`.
    pub fn gravity_ramp(mut self, seconds: Real) -> Self {
        self.scene.gravity_ramp = seconds;
        self
    }

    /// Settles the particles before the run (see [`crate::scene::SettleConfig`]).
    pub fn settle(mut self, settle: crate::scene::SettleConfig) -> Self {
        self.scene.settle = Some(settle);
        self
    }

    /// Periodic axes over `[min, max)`.
    pub fn periodic(mut self, min: Vec3, max: Vec3, axes: [bool; 3]) -> Self {
        self.scene.periodic = Some(PeriodicDomain { min, max, axes });
        self
    }

    /// Adds a material.
    pub fn material(mut self, material: Material) -> Self {
        self.scene.materials.push(material);
        self
    }

    /// Adds a box of fluid at rest.
    pub fn fluid_box(mut self, material: &str, min: Vec3, max: Vec3) -> Self {
        self.scene.fluids.push(FluidBlock {
            material: material.into(),
            shape: FluidShape::Box { min, max },
            velocity: [0.0; 3],
            packing: Default::default(),
        });
        self
    }

    /// Adds any fluid block.
    pub fn fluid(mut self, block: FluidBlock) -> Self {
        self.scene.fluids.push(block);
        self
    }

    /// Adds a closed box container (every face a wall, except across periodic axes).
    pub fn container(mut self, min: Vec3, max: Vec3) -> Self {
        self.scene.boundaries.push(Boundary::Container {
            min,
            max,
            open: Vec::new(),
            moving: Vec::new(),
        });
        self
    }

    /// Adds any boundary.
    pub fn boundary(mut self, boundary: Boundary) -> Self {
        self.scene.boundaries.push(boundary);
        self
    }

    /// Pressure solver.
    pub fn pressure(mut self, pressure: PressureConfig) -> Self {
        self.scene.pressure = pressure;
        self
    }

    /// Viscosity settings.
    pub fn viscosity(mut self, viscosity: ViscosityConfig) -> Self {
        self.scene.viscosity = viscosity;
        self
    }

    /// Time stepping.
    pub fn time_step(mut self, time_step: TimeStepConfig) -> Self {
        self.scene.time_step = time_step;
        self
    }

    /// End time (s).
    pub fn end_time(mut self, t: Real) -> Self {
        self.scene.end_time = t;
        self
    }

    /// Frames per simulated second.
    pub fn fps(mut self, fps: Real) -> Self {
        self.scene.fps = fps;
        self
    }

    /// Position-correction threshold as a fraction of `h` (0 = off).
    pub fn boundary_correction(mut self, fraction: Real) -> Self {
        self.scene.boundary_correction = fraction;
        self
    }

    /// Speed beyond which the run is declared unstable (m/s).
    pub fn max_speed(mut self, speed: Real) -> Self {
        self.scene.max_speed = Some(speed);
        self
    }

    /// The scene, validated.
    pub fn build(self) -> Result<Scene, SceneError> {
        let origin = format!("scene {}", self.scene.name);
        crate::setup::validate(&self.scene, &origin)?;
        Ok(self.scene)
    }

    /// The scene, not validated (for tests of validation).
    pub fn build_unchecked(self) -> Scene {
        self.scene
    }
}
