//! Checkpoints: the complete state of a [`crate::Simulation`] between two steps, as a versioned
//! binary file from which a run continues bit for bit as if it had never stopped.
//!
//! What the next step reads is in it: the clock (step, time, the previous step size and the
//! flow's step, the last pressure iteration count, the next frame), every field of the fluid
//! particles in their current (Morton) order, and the [`SavedState`] of the pressure solver,
//! of each non-pressure force (the viscosity solvers) and of each pipeline stage. Everything else (boundary particles,
//! walls, solver settings, the pipeline itself) is rebuilt from the scene, whose resolved JSON
//! the file carries: a checkpoint is restored only into the scene it was written for (the end
//! time may differ, to run on).
//!
//! Layout (version 2), integers and `Real`s little-endian:
//!
//! ```text
//! magic "SPHCKPT\0" | version u32 | bytes per Real u8 | payload length u64 | payload | FNV-1a u64
//! payload: scene JSON | step u64 | time, dt, flow_dt | pressure iterations u64 | next frame u64
//!          | n u64 | id u32 x n | material u16 x n | position, velocity, acceleration (3 x n)
//!          | density, pressure, mass, rest density, viscosity (n each)
//!          | extra fields: scalar, vector (3 x n), tensor (9 x n, by columns), each as
//!            count, (name, values) | pressure solver: name, state
//!          | non-pressure forces: count, (name, state) | stages: count, (name, state)
//! state: count, (name, length u64, values); strings: length u64 + UTF-8
//! ```
//!
//! The particle fields are written and read by walking the field list of [`FluidParticles`]
//! (`for_each_built_in`, then each list of extra fields), so a field added there is saved
//! with no edit here; the layout changes with it, and so must [`Checkpoint::FORMAT_VERSION`].

mod encoding;

use std::path::Path;

use serde_json::Value;
use sph_kernels::math::Real;
use sph_solvers::{
    ExtraField, ExtraValue, FieldVisitor, FieldVisitorMut, FluidParticles, SavedState,
};
use thiserror::Error;

use crate::{Pipeline, Scene, World};
use encoding::{Decoder, Encoder, REAL_BYTES, ReadFields, WriteFields, checksum};

/// A checkpoint that cannot be read or does not fit: names the file (or the origin of the
/// bytes) and the reason.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The file does not start with [`Checkpoint::MAGIC`].
    #[error("{origin}: not a checkpoint file (it does not start with the checkpoint magic)")]
    NotACheckpoint {
        /// The file.
        origin: String,
    },
    /// Written by a build with another format version.
    #[error("{origin}: checkpoint format version {found}, but this build reads version {expected}")]
    Version {
        /// The file.
        origin: String,
        /// Version in the file.
        found: u32,
        /// [`Checkpoint::FORMAT_VERSION`].
        expected: u32,
    },
    /// Written by a build of another precision (`f64` or the `f32` feature).
    #[error(
        "{origin}: written with {found}-byte numbers, but this build uses {expected}-byte ones"
    )]
    Precision {
        /// The file.
        origin: String,
        /// Bytes per number in the file.
        found: u8,
        /// Bytes per number of this build.
        expected: u8,
    },
    /// The file ends before the data it announces.
    #[error("{origin}: truncated: the file ends inside {what}")]
    Truncated {
        /// The file.
        origin: String,
        /// What was being read.
        what: String,
    },
    /// The checksum does not match the contents.
    #[error("{origin}: damaged: the checksum does not match the contents")]
    Damaged {
        /// The file.
        origin: String,
    },
    /// A part of the file that cannot be right.
    #[error("{origin}: {what}: {reason}")]
    Invalid {
        /// The file.
        origin: String,
        /// The part (`scene`, `stage `time-step``, ...).
        what: String,
        /// What is wrong.
        reason: String,
    },
    /// Written for another scene.
    #[error("{origin}: the checkpoint belongs to another scene: {reason}")]
    OtherScene {
        /// The file.
        origin: String,
        /// The first difference.
        reason: String,
    },
    /// Reading or writing the file failed.
    #[error(transparent)]
    Io(#[from] sph_io::IoError),
}

/// The state of a simulation between two steps (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    origin: String,
    scene_json: String,
    step: u64,
    time: Real,
    dt: Real,
    flow_dt: Real,
    last_pressure_iterations: u64,
    next_frame: u64,
    fluid: FluidParticles,
    pressure: (String, SavedState),
    forces: Vec<(String, SavedState)>,
    stages: Vec<(String, SavedState)>,
}

impl Checkpoint {
    /// First bytes of every checkpoint file.
    pub const MAGIC: [u8; 8] = *b"SPHCKPT\0";
    /// Version of the layout written and read by this build.
    pub const FORMAT_VERSION: u32 = 2;
    /// Name of the checkpoint file in an output folder.
    pub const FILE_NAME: &'static str = "checkpoint.bin";

    /// The state of `world`, `pipeline` and the frame counter of a simulation of `scene`.
    pub(crate) fn capture(
        scene: &Scene,
        world: &World,
        pipeline: &Pipeline,
        next_frame: usize,
    ) -> Self {
        Self {
            origin: format!(
                "checkpoint of scene {} at step {}",
                scene.name, world.clock.step
            ),
            scene_json: scene_value(scene).to_string(),
            step: world.clock.step,
            time: world.clock.time,
            dt: world.clock.dt,
            flow_dt: world.clock.flow_dt,
            last_pressure_iterations: world.clock.last_pressure_iterations as u64,
            next_frame: next_frame as u64,
            fluid: world.fluid.clone(),
            pressure: (
                world.pressure.name().to_string(),
                world.pressure.save_state(),
            ),
            forces: world
                .forces
                .iter()
                .map(|v| (v.name().to_string(), v.save_state()))
                .collect(),
            stages: pipeline.save_states(),
        }
    }

    /// Steps completed when it was written.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// Simulated time when it was written (s).
    pub fn time(&self) -> Real {
        self.time
    }

    /// The frame the resumed run writes first.
    pub fn next_frame(&self) -> usize {
        self.next_frame as usize
    }

    /// The file it was read from, or what it was taken of.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The resolved scene it belongs to, as JSON.
    pub fn scene_json(&self) -> &str {
        &self.scene_json
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut p = Encoder::default();
        p.str(&self.scene_json);
        p.u64(self.step);
        p.real(self.time);
        p.real(self.dt);
        p.real(self.flow_dt);
        p.u64(self.last_pressure_iterations);
        p.u64(self.next_frame);
        let f = &self.fluid;
        p.len(f.len());
        let Ok(()) = f.for_each_built_in(&mut WriteFields(&mut p));
        write_extras(&mut p, &f.scalars);
        write_extras(&mut p, &f.vectors);
        write_extras(&mut p, &f.tensors);
        let named = |p: &mut Encoder, (name, state): &(String, SavedState)| {
            p.str(name);
            p.len(state.entries().len());
            for (entry, values) in state.entries() {
                p.str(entry);
                p.len(values.len());
                p.reals(values);
            }
        };
        named(&mut p, &self.pressure);
        for list in [&self.forces, &self.stages] {
            p.len(list.len());
            list.iter().for_each(|s| named(&mut p, s));
        }
        let mut out = Encoder::default();
        out.bytes.extend_from_slice(&Self::MAGIC);
        out.u32(Self::FORMAT_VERSION);
        out.u8(REAL_BYTES as u8);
        out.len(p.bytes.len());
        out.bytes.extend_from_slice(&p.bytes);
        let sum = checksum(&out.bytes);
        out.u64(sum);
        out.bytes
    }

    /// Reads the bytes of a checkpoint file; `origin` names it in errors.
    ///
    /// # Errors
    ///
    /// Every [`CheckpointError`] but `OtherScene` and `Io`, naming `origin`.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<Self, CheckpointError> {
        let mut d = Decoder::new(bytes, origin);
        let not_a_checkpoint = || CheckpointError::NotACheckpoint {
            origin: origin.to_string(),
        };
        let magic = d
            .take(Self::MAGIC.len(), "the magic")
            .map_err(|_| not_a_checkpoint())?;
        if magic != Self::MAGIC {
            return Err(not_a_checkpoint());
        }
        let version = d.u32("the format version")?;
        if version != Self::FORMAT_VERSION {
            return Err(CheckpointError::Version {
                origin: origin.to_string(),
                found: version,
                expected: Self::FORMAT_VERSION,
            });
        }
        let width = d.u8("the number width")?;
        if width as usize != REAL_BYTES {
            return Err(CheckpointError::Precision {
                origin: origin.to_string(),
                found: width,
                expected: REAL_BYTES as u8,
            });
        }
        let length = d.u64("the payload length")?;
        let payload = usize::try_from(length)
            .ok()
            .and_then(|n| d.take(n, "").ok())
            .ok_or_else(|| CheckpointError::Truncated {
                origin: origin.to_string(),
                what: format!(
                    "the payload ({} bytes present, {length} announced)",
                    bytes.len().saturating_sub(Self::MAGIC.len() + 13)
                ),
            })?;
        let body = bytes.len() - d.remaining();
        let stored = d.u64("the checksum")?;
        if !d.is_empty() {
            return Err(CheckpointError::Invalid {
                origin: origin.to_string(),
                what: "the end".into(),
                reason: "bytes follow the checksum".into(),
            });
        }
        if checksum(&bytes[..body]) != stored {
            return Err(CheckpointError::Damaged {
                origin: origin.to_string(),
            });
        }
        Self::decode_payload(Decoder::new(payload, origin), origin)
    }

    fn decode_payload(mut d: Decoder, origin: &str) -> Result<Self, CheckpointError> {
        let scene_json = d.string("the scene")?;
        let step = d.u64("the step")?;
        let time = d.real("the time")?;
        let dt = d.real("the step size")?;
        let flow_dt = d.real("the flow's step size")?;
        let last_pressure_iterations = d.u64("the pressure iterations")?;
        let next_frame = d.u64("the next frame")?;
        let n = d.len(4, "the particle count")?;
        let mut fluid = FluidParticles::default();
        fluid.for_each_built_in_mut(&mut ReadFields { decoder: &mut d, n })?;
        read_extras(&mut d, n, "scalar", &mut fluid.scalars)?;
        read_extras(&mut d, n, "vector", &mut fluid.vectors)?;
        read_extras(&mut d, n, "tensor", &mut fluid.tensors)?;
        let named =
            |d: &mut Decoder, what: &str| -> Result<(String, SavedState), CheckpointError> {
                let name = d.string(what)?;
                let mut state = SavedState::new();
                for _ in 0..d.len(16, what)? {
                    let entry = d.string(what)?;
                    let len = d.len(REAL_BYTES, what)?;
                    state.push(entry, d.reals(len, what)?);
                }
                Ok((name, state))
            };
        let pressure = named(&mut d, "the pressure solver's state")?;
        let mut lists = [Vec::new(), Vec::new()];
        for (list, what) in lists
            .iter_mut()
            .zip(["the non-pressure forces", "the stages"])
        {
            for _ in 0..d.len(16, what)? {
                list.push(named(&mut d, what)?);
            }
        }
        let [forces, stages] = lists;
        if !d.is_empty() {
            return Err(CheckpointError::Invalid {
                origin: origin.to_string(),
                what: "the payload".into(),
                reason: "bytes follow the stages' state".into(),
            });
        }
        Ok(Self {
            origin: origin.to_string(),
            scene_json,
            step,
            time,
            dt,
            flow_dt,
            last_pressure_iterations,
            next_frame,
            fluid,
            pressure,
            forces,
            stages,
        })
    }

    /// Reads a checkpoint file.
    ///
    /// # Errors
    ///
    /// [`CheckpointError::Io`] when the file cannot be read, else as [`Checkpoint::from_bytes`].
    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|error| sph_io::IoError::Io {
            path: path.to_path_buf(),
            action: "read the checkpoint",
            error,
        })?;
        Self::from_bytes(&bytes, &path.display().to_string())
    }

    /// Writes the checkpoint to `path` atomically (a temporary file in the same folder, then
    /// renamed), so that a run stopped while writing leaves the previous checkpoint intact.
    ///
    /// # Errors
    ///
    /// [`CheckpointError::Io`] naming `path`.
    pub fn write(&self, path: &Path) -> Result<(), CheckpointError> {
        sph_io::write_file_atomic(path, &self.to_bytes())?;
        Ok(())
    }

    /// Checks that the checkpoint belongs to `scene`: the resolved scenes must agree in every
    /// field but `end_time`.
    ///
    /// # Errors
    ///
    /// [`CheckpointError::OtherScene`] naming the first field that differs, or
    /// [`CheckpointError::Invalid`] when the stored scene is not JSON.
    pub fn check_scene(&self, scene: &Scene) -> Result<(), CheckpointError> {
        let stored: Value =
            serde_json::from_str(&self.scene_json).map_err(|e| CheckpointError::Invalid {
                origin: self.origin.clone(),
                what: "the scene".into(),
                reason: format!("not JSON: {e}"),
            })?;
        match first_difference(&stored, &scene_value(scene), String::new()) {
            None => Ok(()),
            Some(reason) => Err(CheckpointError::OtherScene {
                origin: self.origin.clone(),
                reason,
            }),
        }
    }

    /// Puts the checkpoint's state into a simulation freshly built from its scene; returns the
    /// next frame.
    pub(crate) fn restore(
        self,
        scene: &Scene,
        world: &mut World,
        pipeline: &mut Pipeline,
    ) -> Result<usize, CheckpointError> {
        self.check_scene(scene)?;
        let origin = self.origin;
        let invalid = |what: &str, reason: String| CheckpointError::Invalid {
            origin: origin.clone(),
            what: what.to_string(),
            reason,
        };
        let materials = scene.materials.len();
        if let Some(k) = self
            .fluid
            .material
            .iter()
            .position(|&m| m as usize >= materials)
        {
            return Err(invalid(
                "the materials",
                format!(
                    "particle id {} has material {}, the scene has {materials}",
                    self.fluid.id[k], self.fluid.material[k]
                ),
            ));
        }
        let n = self.fluid.len();
        let (name, state) = self.pressure;
        if name != world.pressure.name() {
            return Err(invalid(
                "the pressure solver",
                format!(
                    "`{name}` in the checkpoint, `{}` here",
                    world.pressure.name()
                ),
            ));
        }
        world
            .pressure
            .restore_state(state, n)
            .map_err(|e| invalid(&format!("pressure solver `{name}`"), e.to_string()))?;
        let here: Vec<&str> = world.forces.iter().map(|v| v.name()).collect();
        let saved: Vec<&str> = self.forces.iter().map(|(n, _)| n.as_str()).collect();
        if here != saved {
            return Err(invalid(
                "the non-pressure forces",
                format!(
                    "[{}] in the checkpoint, [{}] here",
                    saved.join(", "),
                    here.join(", ")
                ),
            ));
        }
        for (force, (name, state)) in world.forces.iter_mut().zip(self.forces) {
            force
                .restore_state(state, n)
                .map_err(|e| invalid(&format!("non-pressure force `{name}`"), e.to_string()))?;
        }
        pipeline
            .restore_states(self.stages)
            .map_err(|(what, reason)| invalid(&what, reason))?;
        world.fluid = self.fluid;
        world.clock.step = self.step;
        world.clock.time = self.time;
        world.clock.dt = self.dt;
        world.clock.flow_dt = self.flow_dt;
        world.clock.last_pressure_iterations = self.last_pressure_iterations as usize;
        world.clock.next_stop = None;
        Ok(self.next_frame as usize)
    }
}

/// The extra fields of one type: count, then (name, values) each.
fn write_extras<T: ExtraValue>(p: &mut Encoder, fields: &[ExtraField<T>]) {
    p.len(fields.len());
    for f in fields {
        p.str(&f.name);
        let Ok(()) = WriteFields(p).visit(&f.name, &f.values);
    }
}

/// Reads what [`write_extras`] wrote for `n` particles into `fields`; `kind` names the type.
fn read_extras<T: ExtraValue>(
    d: &mut Decoder,
    n: usize,
    kind: &str,
    fields: &mut Vec<ExtraField<T>>,
) -> Result<(), CheckpointError> {
    for _ in 0..d.len(8, &format!("the {kind} fields"))? {
        let name = d.string(&format!("a {kind} field's name"))?;
        let mut values = Vec::new();
        ReadFields { decoder: d, n }.visit(&name, &mut values)?;
        fields.push(ExtraField {
            name: name.into(),
            values,
        });
    }
    Ok(())
}

/// The scene as JSON without its end time (a resumed run may go further).
fn scene_value(scene: &Scene) -> Value {
    let mut value = serde_json::to_value(scene).unwrap_or(Value::Null);
    if let Value::Object(map) = &mut value {
        map.remove("end_time");
    }
    value
}

/// The JSON path of the first value that differs, with both values.
fn first_difference(stored: &Value, current: &Value, path: String) -> Option<String> {
    let here = || {
        if path.is_empty() {
            ".".to_string()
        } else {
            path.clone()
        }
    };
    match (stored, current) {
        (Value::Object(a), Value::Object(b)) => {
            for (key, va) in a {
                let sub = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                match b.get(key) {
                    Some(vb) => {
                        if let Some(d) = first_difference(va, vb, sub) {
                            return Some(d);
                        }
                    }
                    None => return Some(format!("{sub}: present in the checkpoint, absent here")),
                }
            }
            b.keys().find(|k| !a.contains_key(*k)).map(|k| {
                format!(
                    "{}: absent in the checkpoint, present here",
                    if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    }
                )
            })
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => a
            .iter()
            .zip(b)
            .enumerate()
            .find_map(|(i, (x, y))| first_difference(x, y, format!("{path}[{i}]"))),
        _ if stored == current => None,
        _ => Some(format!(
            "{}: {stored} in the checkpoint, {current} here",
            here()
        )),
    }
}
