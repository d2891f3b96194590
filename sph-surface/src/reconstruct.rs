//! Particles to a surface: splashsurf_lib's marching cubes on the particles' density, then
//! the particles' fields interpolated to the vertices.

use splashsurf_lib::nalgebra::Vector3;
use splashsurf_lib::postprocessing::par_laplacian_smoothing_inplace;
use splashsurf_lib::{Parameters, SpatialDecomposition, mesh::Mesh3d};

use crate::interpolate::interpolate_fields;
use crate::{SurfaceError, SurfaceMesh, SurfaceSettings, VertexField};

/// The surface of the particles at `positions`, with `fields` (name, one value per particle)
/// interpolated to its vertices. `origin` names the particles in errors (the frame file).
///
/// The mesh is closed around every part of the fluid dense enough to reach the threshold;
/// scattered particles far from the rest may give no surface at all, and a frame of such
/// particles gives an empty mesh.
///
/// # Errors
///
/// [`SurfaceError::BadSetting`] for settings out of range, [`SurfaceError::BadParticles`] for
/// no particles, a non-finite position or a field whose length is not the number of particles,
/// [`SurfaceError::Reconstruction`] when splashsurf_lib fails.
pub fn reconstruct(
    origin: &str,
    positions: &[[f64; 3]],
    fields: &[(&str, &[f64])],
    settings: &SurfaceSettings,
) -> Result<SurfaceMesh, SurfaceError> {
    settings.validate(origin)?;
    let bad = |reason: String| SurfaceError::BadParticles {
        origin: origin.to_string(),
        reason,
    };
    if positions.is_empty() {
        return Err(bad("there are no particles, so there is no surface".into()));
    }
    if let Some(i) = positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err(bad(format!(
            "particle {i} has a non-finite position {:?}",
            positions[i]
        )));
    }
    if let Some((name, values)) = fields.iter().find(|(_, v)| v.len() != positions.len()) {
        return Err(bad(format!(
            "field `{name}` has {} values for {} particles",
            values.len(),
            positions.len()
        )));
    }
    let r = settings.particle_radius;
    let mut parameters = Parameters::new(r, settings.support_radius, settings.cube_size * r);
    parameters.iso_surface_threshold = settings.iso_threshold;
    // Vectorisation is for single precision only.
    parameters.enable_simd = false;
    parameters.enable_multi_threading = false;
    parameters.spatial_decomposition = SpatialDecomposition::default();
    let points: Vec<Vector3<f64>> = positions
        .iter()
        .map(|p| Vector3::new(p[0], p[1], p[2]))
        .collect();
    // splashsurf_lib's parallel parts (the reconstruction's subdomains, the smoothing, the
    // vertex normals) sum in an order that depends on the threads; in a pool of one thread
    // the mesh is the same on every run, as the project's results must be.
    let sequential = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| SurfaceError::Reconstruction {
            origin: origin.to_string(),
            source: Box::new(e),
        })?;
    let (mesh, normals) = sequential.install(|| {
        let surface = splashsurf_lib::reconstruct_surface::<i64, f64>(&points, &parameters)
            .map_err(|e| SurfaceError::Reconstruction {
                origin: origin.to_string(),
                source: Box::new(e),
            })?;
        let mut mesh = surface.mesh;
        if settings.smoothing_iterations > 0 {
            let connectivity = mesh.vertex_vertex_connectivity();
            let weights = vec![1.0; mesh.vertices.len()];
            par_laplacian_smoothing_inplace(
                &mut mesh,
                &connectivity,
                settings.smoothing_iterations as usize,
                crate::settings::SMOOTHING_WEIGHT,
                &weights,
            );
        }
        let normals: Vec<[f64; 3]> = mesh
            .vertex_normals()
            .iter()
            .map(|n| [n.x, n.y, n.z])
            .collect();
        Ok::<_, SurfaceError>((mesh, normals))
    })?;
    let vertices: Vec<[f64; 3]> = mesh.vertices.iter().map(|v| [v.x, v.y, v.z]).collect();
    let columns: Vec<&[f64]> = fields.iter().map(|(_, v)| *v).collect();
    let values = interpolate_fields(
        origin,
        &vertices,
        positions,
        &columns,
        settings.kernel,
        settings.support_radius,
    )?;
    Ok(SurfaceMesh {
        vertices,
        normals,
        triangles: mesh.triangles,
        fields: fields
            .iter()
            .zip(values)
            .map(|((name, _), values)| VertexField {
                name: name.to_string(),
                values,
            })
            .collect(),
        time: None,
    })
}
