//! Scene descriptions: what to simulate, as data (JSON through serde) or through a builder.

use serde::{Deserialize, Serialize};
use sph_kernels::KernelChoice;
use sph_kernels::math::Real;

use crate::SceneError;

/// A 3D vector in scene files: `[x, y, z]`.
pub type Vec3 = [Real; 3];

/// A complete scene. Every field except `name`, `particle_radius`, `materials`, `fluids` and
/// `end_time` has a default; [`crate::Simulation::new`] and [`crate::SceneBuilder::build`] check
/// the values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Scene name (output folder default, logs).
    pub name: String,
    /// Free text: what the scene shows, where its parameters come from.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Particle radius `r` (m); particles are sampled at spacing `2r`.
    pub particle_radius: Real,
    /// Smoothing kernel.
    #[serde(default)]
    pub kernel: KernelChoice,
    /// Support radius over particle spacing, `h / 2r` (2 gives the customary `h = 4r`).
    #[serde(default = "default_support_ratio")]
    pub support_ratio: Real,
    /// Gravity, or any body force per unit mass (m/s^2).
    #[serde(default = "default_gravity")]
    pub gravity: Vec3,
    /// Time (s) over which gravity is ramped up smoothly from zero (`(1 - cos(pi t / T)) / 2`),
    /// so that a fluid placed at rest density settles under its weight without the pressure
    /// wave a sudden load excites (0 = full gravity from the start).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub gravity_ramp: Real,
    /// Periodic axes and their extent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub periodic: Option<PeriodicDomain>,
    /// Region the fluid must stay in; a particle leaving it stops the run. Defaults to the box
    /// around all boundary particles grown by one support radius (no check without boundaries).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<BoxShape>,
    /// Fluid materials, referenced by name from the fluid blocks.
    pub materials: Vec<Material>,
    /// Fluid blocks.
    pub fluids: Vec<FluidBlock>,
    /// Boundaries (walls, obstacles).
    #[serde(default)]
    pub boundaries: Vec<Boundary>,
    /// Pressure solver.
    #[serde(default)]
    pub pressure: PressureConfig,
    /// Viscosity solver (used only when a material has a non-zero viscosity).
    #[serde(default)]
    pub viscosity: ViscosityConfig,
    /// Time stepping.
    #[serde(default)]
    pub time_step: TimeStepConfig,
    /// Simulated time at which the run ends (s).
    pub end_time: Real,
    /// Frames written per simulated second.
    #[serde(default = "default_fps")]
    pub fps: Real,
    /// Steps between reorderings of the particles along a Morton curve (0 = never).
    #[serde(default = "default_reorder_interval")]
    pub reorder_interval: u32,
    /// Distance to the boundary particles of obstacles, as a fraction of the support radius,
    /// below which the position correction of MODEL.md section 5 pushes a fluid particle back
    /// (0 switches it off). MODEL.md writes `0.5 h`; with `h = 4r` that is exactly the rest
    /// distance of the first fluid layer from the wall, so the rule would fire on every slightly
    /// compressed wall particle and carry the fluid instead of the pressure. The default
    /// `0.25 h` (one particle radius) keeps it a safety net against real penetration.
    /// (Container faces always keep the fluid inside; see `Boundary::Container`.)
    #[serde(default = "default_boundary_correction")]
    pub boundary_correction: Real,
    /// Speed (m/s) above which the run is declared unstable. Defaults to ten times the larger of
    /// the free-fall speed over the domain and the fastest initial speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<Real>,
    /// A phase before `t = 0` in which the particles settle into an arrangement at rest (see
    /// [`SettleConfig`]). Unset: the run starts from the particle lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<SettleConfig>,
}

/// The default support ratio (support radius in particle spacings) of a scene: the one at
/// which the compressed lattice of a fluid at rest is stable with the default kernel
/// (ARCHITECTURE.md, "Stability of the particle lattice at rest").
pub const DEFAULT_SUPPORT_RATIO: Real = 2.0;

fn default_support_ratio() -> Real {
    DEFAULT_SUPPORT_RATIO
}
fn default_gravity() -> Vec3 {
    [0.0, -9.81, 0.0]
}
fn is_zero(x: &Real) -> bool {
    *x == 0.0
}
fn default_fps() -> Real {
    30.0
}
fn default_boundary_correction() -> Real {
    0.25
}
fn default_reorder_interval() -> u32 {
    20
}

/// Periodic axes of the domain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeriodicDomain {
    /// Lower corner of the periodic box.
    pub min: Vec3,
    /// Upper corner of the periodic box.
    pub max: Vec3,
    /// Which axes wrap around.
    pub axes: [bool; 3],
}

/// A fluid material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name referenced by fluid blocks.
    pub name: String,
    /// Rest density `rho0` (kg/m^3).
    pub density: Real,
    /// Kinematic viscosity `nu` (m^2/s) of a Newtonian fluid; `mu / rho0` for a dynamic
    /// viscosity `mu`. Leave it out (0) when `rheology` is given.
    #[serde(default)]
    pub viscosity: Real,
    /// A viscosity that depends on the shear rate (Cross, Carreau, power law,
    /// Herschel-Bulkley, Casson, tabulated; see `sph_rheology::RheologyConfig`), with its
    /// parameters in the units it states. None: the constant `viscosity`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rheology: Option<sph_rheology::RheologyConfig>,
}

impl Material {
    /// Water at 20 C: `rho0 = 1000`, `nu = 1e-6`.
    pub fn water() -> Self {
        Self::newtonian("water", 1000.0, 1.0e-6)
    }

    /// A Newtonian fluid of rest density `density` (kg/m^3) and kinematic viscosity
    /// `viscosity` (m^2/s).
    pub fn newtonian(name: impl Into<String>, density: Real, viscosity: Real) -> Self {
        Self {
            name: name.into(),
            density,
            viscosity,
            rheology: None,
        }
    }

    /// A fluid of rest density `density` (kg/m^3) whose viscosity follows `rheology`.
    pub fn non_newtonian(
        name: impl Into<String>,
        density: Real,
        rheology: sph_rheology::RheologyConfig,
    ) -> Self {
        Self {
            name: name.into(),
            density,
            viscosity: 0.0,
            rheology: Some(rheology),
        }
    }
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxShape {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

/// The region a fluid block fills.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "type", deny_unknown_fields)]
pub enum FluidShape {
    /// An axis-aligned box, filled on a lattice at spacing `2r` starting `r` inside its faces.
    Box {
        /// Lower corner.
        min: Vec3,
        /// Upper corner.
        max: Vec3,
    },
    /// A ball, the lattice points (aligned with the ball's bounding box) inside it.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: Real,
    },
}

/// A block of fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    /// Material name.
    pub material: String,
    /// Region.
    pub shape: FluidShape,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: Vec3,
    /// How the particles are arranged at the start.
    #[serde(default)]
    pub packing: Packing,
}

/// The arrangement of a fluid block's particles at the start, at one particle per `(2r)^3`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Packing {
    /// Simple cubic lattice of spacing `2r`: layers parallel to the faces, as the channel
    /// validations need.
    #[default]
    Cubic,
    /// Face-centred cubic (hexagonal close) packing.
    Hexagonal,
}

/// Faces of a box, by name: `x_min`, `x_max`, `y_min`, `y_max`, `z_min`, `z_max`.
pub const FACE_NAMES: [&str; 6] = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];

/// A boundary object: a container (mirror walls) or an obstacle sampled with boundary particles
/// of spacing `2r`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "type", deny_unknown_fields)]
pub enum Boundary {
    /// The inside of a box is the fluid region; its faces are mirror walls: every fluid particle
    /// within a support radius of a face sees its mirror image across the face (and across two
    /// or three faces near edges and corners), so any box size holds water, fluid slides along
    /// a face without lattice friction, and the no-slip plane lies on the face. A particle that
    /// crosses a face is put back inside (a safety net, counted in `position_corrections`).
    Container {
        /// Lower corner of the inside.
        min: Vec3,
        /// Upper corner of the inside.
        max: Vec3,
        /// Faces left open (names from [`FACE_NAMES`]); walls across periodic axes are left
        /// out automatically.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        open: Vec<String>,
        /// Faces that slide in their own plane (a Couette lid, a conveyor floor).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        moving: Vec<MovingFace>,
    },
    /// A rectangular plane patch with layers behind it.
    Plane {
        /// Centre of the patch.
        center: Vec3,
        /// Normal pointing to the fluid side.
        normal: Vec3,
        /// A direction in the plane for the first extent.
        tangent: Vec3,
        /// Extent along `tangent` and along `normal x tangent`.
        size: [Real; 2],
        /// Layers.
        #[serde(default = "default_layers")]
        layers: usize,
    },
    /// A spherical obstacle.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: Real,
        /// Layers (inwards).
        #[serde(default = "default_layers")]
        layers: usize,
    },
    /// A closed cylindrical obstacle.
    Cylinder {
        /// Centre of the bottom cap.
        base: Vec3,
        /// Axis direction (normalised when sampled).
        axis: Vec3,
        /// Radius.
        radius: Real,
        /// Height along the axis.
        height: Real,
        /// Layers (inwards).
        #[serde(default = "default_layers")]
        layers: usize,
    },
    /// A closed triangle mesh read from an OBJ file, scaled then translated.
    Mesh {
        /// Path to the OBJ file (relative paths are relative to the scene file's folder).
        path: String,
        /// Uniform scale.
        #[serde(default = "default_scale")]
        scale: Real,
        /// Translation after scaling.
        #[serde(default)]
        translate: Vec3,
        /// Layers (inwards).
        #[serde(default = "default_layers")]
        layers: usize,
    },
}

/// A container face sliding in its own plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingFace {
    /// Face name (from [`FACE_NAMES`]).
    pub face: String,
    /// Velocity (m/s); its component along the face's normal must be zero.
    pub velocity: Vec3,
}

fn default_layers() -> usize {
    2
}
fn default_scale() -> Real {
    1.0
}

/// Pressure solver and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "type", deny_unknown_fields)]
pub enum PressureConfig {
    /// DFSPH (Bender & Koschier), the production solver.
    Dfsph {
        /// Average density error tolerance, fraction of `rho0`.
        #[serde(default = "default_density_tolerance")]
        density_tolerance: Real,
        /// Average divergence error tolerance, fraction of `rho0 / dt`.
        #[serde(default = "default_divergence_tolerance")]
        divergence_tolerance: Real,
        /// Minimum constant-density iterations. Left out: 1 for fluid with a free surface, 0
        /// for a fluid that fills an enclosed domain. With a free surface, a solve that may
        /// stop before its first iteration keeps only the warm start, half the previous
        /// pressure, so over a run of short (viscosity-bound) steps the pressure fades and the
        /// fluid collapses into itself: the falling blocks of E1 then threw particles out at
        /// 20-40 m/s. In an enclosed channel, a forced iteration on a residual at round-off
        /// level injects noise at a rate that grows as the step shrinks: a Cross fluid in the
        /// channel of VALIDATION.md section 3 went from 1.7% to 570% profile error with it.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        min_density_iterations: Option<usize>,
        /// Maximum constant-density iterations.
        #[serde(default = "default_max_iterations")]
        max_density_iterations: usize,
        /// Minimum divergence-free iterations.
        #[serde(default = "default_min_divergence_iterations")]
        min_divergence_iterations: usize,
        /// Maximum divergence-free iterations.
        #[serde(default = "default_max_iterations")]
        max_divergence_iterations: usize,
        /// Run the divergence-free solver (on by default, as Bender & Koschier's algorithm).
        #[serde(default = "default_true")]
        divergence_solve: bool,
        /// Start the constant-density solve from half the previous step's pressure.
        #[serde(default = "default_true")]
        warm_start: bool,
        /// Relaxation factor of the projected Jacobi iterations, in (0, 1] (see
        /// `sph_solvers::DfsphParams::relaxation`). Unset, it follows from the kernel and the
        /// support: `1.4 / lambda_max`, with `lambda_max` the largest eigenvalue of the
        /// diagonally scaled pressure operator on the particle lattice (0.54 for Wendland C2
        /// and 0.50 for the cubic spline at `h = 2 dx`, 0.33 and 0.29 at `h = 2.6 dx`), so that the iteration converges with a
        /// margin for disordered particles.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        relaxation: Option<Real>,
    },
    /// WCSPH with the Tait equation, clamped at zero.
    Wcsph {
        /// Numerical speed of sound (m/s).
        speed_of_sound: Real,
        /// Tait exponent.
        #[serde(default = "default_exponent")]
        exponent: Real,
        /// Carry the particles with the transport velocity of Adami, Hu & Adams (2013) in
        /// place of lifting the pressure to zero: for a fluid that fills a periodic domain.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        transport_velocity: Option<TransportVelocityConfig>,
    },
}

/// The scene's `settle`: the scene's own steps run for `duration` before `t = 0`, from the
/// lattice displaced across gravity by up to `jitter` spacings per axis (a fixed sequence, so
/// every run settles the same way), with the velocities damped by `exp(-dt / damping_time)` after
/// each step (set to zero when `damping_time` is 0) and the Newtonian materials at `viscosity`.
/// The run then starts from the settled positions at rest, at full gravity, with the pressure
/// solver's state of the last step.
///
/// Why: the lattice is not a rest state of the SPH equations at a free surface. Its top layer
/// sits on the layer below like a ball on a ball and gives way once perturbed (ARCHITECTURE.md,
/// "Known limitations"); a tank started from it stirs for seconds. The settled arrangement
/// stays at rest (the hydrostatic tanks of `sph-sim/tests/hydrostatic.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettleConfig {
    /// Simulated time of the settling phase (s).
    pub duration: Real,
    /// Time constant of the velocity damping (s). Zero sets the velocities to zero after every
    /// step: the particles then move only within each step, pushed by the pressure and, in a
    /// periodic fluid with `pressure.transport_velocity`, by the transport shift, which packs
    /// them evenly (the start of the Taylor-Green vortex at `Re = 100`,
    /// `sph-sim/tests/taylor_green.rs`).
    #[serde(default = "default_settle_damping_time")]
    pub damping_time: Real,
    /// Largest initial displacement per axis, in particle spacings, across gravity (along
    /// every axis without gravity): it breaks the lattice's symmetry, so that a domain whose
    /// perturbations are round-off settles too.
    #[serde(default = "default_settle_jitter")]
    pub jitter: Real,
    /// Kinematic viscosity (m^2/s) of the Newtonian materials while settling (unset: their
    /// own). A lower one lets the arrangement change sooner; rheology materials keep their
    /// model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity: Option<Real>,
}

impl SettleConfig {
    /// Settling for `duration` seconds with the default damping time and jitter and the
    /// materials' own viscosity.
    pub fn new(duration: Real) -> Self {
        Self {
            duration,
            damping_time: default_settle_damping_time(),
            jitter: default_settle_jitter(),
            viscosity: None,
        }
    }
}

fn default_settle_damping_time() -> Real {
    0.2
}
fn default_settle_jitter() -> Real {
    0.01
}

/// The scene's `pressure.transport_velocity`: see `sph_solvers::TransportVelocity`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct TransportVelocityConfig {
    /// Background pressure of the shift (Pa). Unset: `rho0 c_s^2`, with the largest rest
    /// density of the scene's materials.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub background_pressure: Option<Real>,
}

fn default_density_tolerance() -> Real {
    0.0001
}
fn default_divergence_tolerance() -> Real {
    0.001
}
fn default_min_divergence_iterations() -> usize {
    0
}
fn default_max_iterations() -> usize {
    100
}
fn default_true() -> bool {
    true
}
fn default_exponent() -> Real {
    7.0
}

impl Default for PressureConfig {
    fn default() -> Self {
        PressureConfig::dfsph()
    }
}

impl PressureConfig {
    /// DFSPH with the default parameters.
    pub fn dfsph() -> Self {
        PressureConfig::Dfsph {
            density_tolerance: default_density_tolerance(),
            divergence_tolerance: default_divergence_tolerance(),
            min_density_iterations: None,
            max_density_iterations: default_max_iterations(),
            min_divergence_iterations: default_min_divergence_iterations(),
            max_divergence_iterations: default_max_iterations(),
            divergence_solve: true,
            warm_start: true,
            relaxation: None,
        }
    }

    /// DFSPH with the default parameters but the given `density_tolerance` and
    /// `divergence_tolerance` (the fields of [`PressureConfig::Dfsph`]).
    pub fn dfsph_with_tolerances(density_tolerance: Real, divergence_tolerance: Real) -> Self {
        let mut pressure = PressureConfig::dfsph();
        if let PressureConfig::Dfsph {
            density_tolerance: density,
            divergence_tolerance: divergence,
            ..
        } = &mut pressure
        {
            *density = density_tolerance;
            *divergence = divergence_tolerance;
        }
        pressure
    }

    /// WCSPH with the given speed of sound.
    pub fn wcsph(speed_of_sound: Real) -> Self {
        PressureConfig::Wcsph {
            speed_of_sound,
            exponent: default_exponent(),
            transport_velocity: None,
        }
    }

    /// `"dfsph"` or `"wcsph"`.
    pub fn kind(&self) -> &'static str {
        match self {
            PressureConfig::Dfsph { .. } => "dfsph",
            PressureConfig::Wcsph { .. } => "wcsph",
        }
    }
}

/// How the fluid rubs against walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WallCondition {
    /// No-slip.
    #[default]
    NoSlip,
    /// Free slip.
    Slip,
}

/// Pair mean of the viscosity, for fluids whose viscosity varies from particle to particle.
///
/// Used by the Laplacian operator. Harmonic is the default, chosen by the channel flows of
/// VALIDATION.md section 3 run with that operator: at 20 particles across, the steady profile
/// error of the Cross channel is 0.18% with it against 0.65% with the arithmetic mean, of the power-law channel (`n = 0.5`) 0.68% against 1.33%,
/// of the Bingham channel 0.29% against 1.15%; only the thickening power law (`n = 1.5`) is
/// slightly worse with it, 0.50% against 0.41%. Shear stress passes from layer to layer in
/// series, and the viscosity of two layers in series is their harmonic mean. Both are equal
/// where the viscosities are (a Newtonian fluid).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityMean {
    /// Arithmetic, `(nu_i + nu_j) / 2`.
    Arithmetic,
    /// Harmonic, `2 nu_i nu_j / (nu_i + nu_j)`.
    #[default]
    Harmonic,
}

/// The discrete viscous operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityOperator {
    /// [`ViscosityOperator::Stress`] when a material's viscosity depends on the shear rate (it
    /// then varies from particle to particle, and only the stress form keeps angular momentum),
    /// [`ViscosityOperator::Laplacian`] otherwise.
    #[default]
    Auto,
    /// Morris's Laplacian, normalised on the particle lattice (`sph_solvers::ExplicitViscosity`):
    /// the most accurate in channel flow; angular momentum is conserved only on a symmetric
    /// neighbourhood.
    Laplacian,
    /// The divergence of the stress `2 mu D` from corrected velocity gradients
    /// (`sph_solvers::StressViscosity`): conserves angular momentum to round-off however the
    /// viscosity varies; uses no pair mean.
    Stress,
}

/// Viscosity solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscosityConfig {
    /// The discrete operator.
    #[serde(default)]
    pub operator: ViscosityOperator,
    /// Wall condition.
    #[serde(default)]
    pub wall: WallCondition,
    /// Pair mean of the Laplacian operator (the stress operator uses each particle's own
    /// viscosity).
    #[serde(default)]
    pub mean: ViscosityMean,
    /// Fraction of the explicit viscosity's stability limit `2 / lambda_max` that the time
    /// step may use (`lambda_max` the largest eigenvalue of the viscosity operator, estimated
    /// every step; see `sph_solvers::ExplicitViscosity` and `sph_solvers::StressViscosity`).
    #[serde(default = "default_viscous_cfl")]
    pub cfl: Real,
    /// Monaghan artificial viscosity on top of the material viscosity (none by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial: Option<ArtificialViscosityConfig>,
}

/// Monaghan's artificial viscosity `alpha c h mu_ij / rho_ij` on approaching pairs (see
/// `sph_solvers::ArtificialViscosity`), the numerical dissipation of classical WCSPH codes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscosityConfig {
    /// Dimensionless coefficient (0.01 to 0.1 customary).
    pub alpha: Real,
    /// Speed of sound (m/s); defaults to the WCSPH solver's, or for DFSPH to
    /// [`Scene::default_speed_of_sound`] (ten times the free-fall speed over the fluid height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_of_sound: Option<Real>,
}

fn default_viscous_cfl() -> Real {
    0.8
}

impl Default for ViscosityConfig {
    fn default() -> Self {
        Self {
            operator: ViscosityOperator::Auto,
            wall: WallCondition::NoSlip,
            mean: ViscosityMean::Harmonic,
            cfl: default_viscous_cfl(),
            artificial: None,
        }
    }
}

/// Time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "mode", deny_unknown_fields)]
pub enum TimeStepConfig {
    /// `dt = min(cfl r / v_max, solver bounds)` within `[min, max]`.
    Adaptive {
        /// CFL factor `c1`.
        #[serde(default = "default_cfl")]
        cfl: Real,
        /// Lower bound (s); falling below it stops the run.
        #[serde(default = "default_dt_min")]
        min: Real,
        /// Upper bound (s).
        #[serde(default = "default_dt_max")]
        max: Real,
    },
    /// Constant step.
    Fixed {
        /// Step (s).
        dt: Real,
    },
}

fn default_cfl() -> Real {
    0.6
}
fn default_dt_min() -> Real {
    1.0e-7
}
fn default_dt_max() -> Real {
    0.005
}

impl Default for TimeStepConfig {
    fn default() -> Self {
        TimeStepConfig::Adaptive {
            cfl: default_cfl(),
            min: default_dt_min(),
            max: default_dt_max(),
        }
    }
}

impl Scene {
    /// Parses a scene from JSON text; `origin` names the source in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        sph_io::parse_json::<Scene>(text, origin).map_err(|e| json_error(origin, e))
    }

    /// Reads a scene file. Relative mesh paths are resolved against the file's folder.
    pub fn from_file(path: &std::path::Path) -> Result<Scene, SceneError> {
        let origin = path.display().to_string();
        let mut scene: Scene = sph_io::read_json(path).map_err(|e| json_error(&origin, e))?;
        if let Some(dir) = path.parent() {
            for b in &mut scene.boundaries {
                if let Boundary::Mesh { path: p, .. } = b {
                    let candidate = std::path::Path::new(p.as_str());
                    if candidate.is_relative() {
                        let joined = dir.join(candidate);
                        // Absolute, so that the resolved scene written next to the output
                        // still finds the mesh.
                        let resolved = std::path::absolute(&joined).unwrap_or(joined);
                        *p = resolved.display().to_string();
                    }
                }
            }
        }
        Ok(scene)
    }

    /// Checks every value that can be checked without sampling particles or reading mesh
    /// files (the checks [`crate::SceneBuilder::build`] runs); `origin` names the source in
    /// errors. [`crate::Simulation::new`] runs them too, then the checks that need the
    /// particles (a block overlapping a wall, a block outside the domain).
    pub fn validate(&self, origin: &str) -> Result<(), SceneError> {
        crate::setup::validate(self, origin).map(|_| ())
    }

    /// The scene as pretty JSON (the fully resolved scene, runnable again as is).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// Particle spacing `2r`.
    pub fn spacing(&self) -> Real {
        2.0 * self.particle_radius
    }

    /// Support radius `h = support_ratio * 2r`.
    pub fn support_radius(&self) -> Real {
        self.support_ratio * self.spacing()
    }

    /// The speed of sound of the artificial viscosity: its own if the scene gives one, else the
    /// WCSPH solver's, else [`Scene::default_speed_of_sound`].
    pub fn artificial_speed_of_sound(&self) -> Real {
        match (&self.viscosity.artificial, &self.pressure) {
            (
                Some(ArtificialViscosityConfig {
                    speed_of_sound: Some(c),
                    ..
                }),
                _,
            ) => *c,
            (_, PressureConfig::Wcsph { speed_of_sound, .. }) => *speed_of_sound,
            _ => self.default_speed_of_sound(),
        }
    }

    /// A numerical speed of sound for WCSPH: ten times the larger of the free-fall speed
    /// `sqrt(2 |g| H)` over the fluid's height `H` (along gravity) and the fastest initial speed,
    /// so that density errors stay near 1% (MODEL.md section 6).
    pub fn default_speed_of_sound(&self) -> Real {
        let g = self.gravity;
        let g_len = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        let mut lo = Real::INFINITY;
        let mut hi = Real::NEG_INFINITY;
        let mut v_max: Real = 0.0;
        for f in &self.fluids {
            let (a, b) = match f.shape {
                FluidShape::Box { min, max } => (min, max),
                FluidShape::Sphere { center, radius } => (
                    [center[0] - radius, center[1] - radius, center[2] - radius],
                    [center[0] + radius, center[1] + radius, center[2] + radius],
                ),
            };
            if g_len > 0.0 {
                for corner in 0..8 {
                    let p = [
                        if corner & 1 == 0 { a[0] } else { b[0] },
                        if corner & 2 == 0 { a[1] } else { b[1] },
                        if corner & 4 == 0 { a[2] } else { b[2] },
                    ];
                    let along = -(p[0] * g[0] + p[1] * g[1] + p[2] * g[2]) / g_len;
                    lo = lo.min(along);
                    hi = hi.max(along);
                }
            }
            let v = f.velocity;
            v_max = v_max.max((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
        }
        let height = if hi > lo { hi - lo } else { 0.0 };
        let speed = (2.0 * g_len * height).sqrt().max(v_max);
        if speed > 0.0 { 10.0 * speed } else { 10.0 }
    }

    /// The scene with its pressure solver switched to `kind` (`"dfsph"` or `"wcsph"`, the latter
    /// with [`Scene::default_speed_of_sound`]); the current solver's settings are kept when the
    /// kind does not change. Returns `None` for an unknown kind.
    pub fn with_pressure_solver(mut self, kind: &str) -> Option<Scene> {
        if self.pressure.kind() == kind {
            return Some(self);
        }
        self.pressure = match kind {
            "dfsph" => PressureConfig::dfsph(),
            "wcsph" => PressureConfig::wcsph(self.default_speed_of_sound()),
            _ => return None,
        };
        Some(self)
    }

    /// A builder starting from an empty scene with defaults.
    pub fn builder(name: impl Into<String>) -> crate::SceneBuilder {
        crate::SceneBuilder::new(name)
    }
}

/// Turns an [`sph_io::IoError`] from JSON reading into a [`SceneError`] with path and reason.
fn json_error(origin: &str, e: sph_io::IoError) -> SceneError {
    match e {
        sph_io::IoError::Json {
            json_path,
            reason,
            line,
            column,
            ..
        } => SceneError::new(
            if line > 0 {
                format!("{origin}:{line}:{column}")
            } else {
                origin.to_string()
            },
            if json_path.is_empty() {
                ".".to_string()
            } else {
                json_path
            },
            reason,
        ),
        sph_io::IoError::Io { action, error, .. } => {
            SceneError::new(origin, ".", format!("cannot {action}: {error}"))
        }
        other => SceneError::new(origin, ".", "cannot read the scene").caused_by(other),
    }
}
