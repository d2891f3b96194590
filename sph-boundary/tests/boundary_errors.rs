//! Malformed input gives typed errors.

use std::path::PathBuf;

use sph_boundary::{
    BoundaryError, Cylinder, ObjProblem, PlanePatch, TriangleMesh, Walls, box_container, cylinder,
    plane_patch, sample_mesh, sphere,
};
use sph_kernels::math::{Aabb, Real, Vector, vector};

const BAD_LENGTHS: [Real; 5] = [Real::NAN, Real::INFINITY, Real::NEG_INFINITY, 0.0, -0.1];

fn unit_box() -> Aabb {
    Aabb::new(Vector::ZERO, Vector::ONE)
}

fn patch() -> PlanePatch {
    PlanePatch {
        center: Vector::ZERO,
        normal: vector(0.0, 0.0, 1.0),
        u_axis: vector(1.0, 0.0, 0.0),
        size: [1.0, 1.0],
    }
}

fn cyl() -> Cylinder {
    Cylinder {
        base: Vector::ZERO,
        axis: vector(0.0, 0.0, 1.0),
        radius: 0.5,
        height: 1.0,
    }
}

fn cube_mesh() -> TriangleMesh {
    TriangleMesh::read_obj(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/cube.obj")).unwrap()
}

fn is_spacing_error(e: BoundaryError) -> bool {
    matches!(
        e,
        BoundaryError::InvalidLength {
            what: "spacing",
            ..
        }
    )
}

#[test]
fn bad_spacing_is_rejected_by_every_sampler() {
    let mesh = cube_mesh();
    for s in BAD_LENGTHS {
        assert!(is_spacing_error(
            box_container(unit_box(), s, 2, Walls::ALL).unwrap_err()
        ));
        assert!(is_spacing_error(plane_patch(&patch(), s, 2).unwrap_err()));
        assert!(is_spacing_error(
            sphere(Vector::ZERO, 1.0, s, 2).unwrap_err()
        ));
        assert!(is_spacing_error(cylinder(&cyl(), s, 2).unwrap_err()));
        assert!(is_spacing_error(sample_mesh(&mesh, s, 2).unwrap_err()));
    }
}

#[test]
fn zero_layers_is_rejected_by_every_sampler() {
    let mesh = cube_mesh();
    let zero = |e: BoundaryError| matches!(e, BoundaryError::ZeroLayers);
    assert!(zero(
        box_container(unit_box(), 0.1, 0, Walls::ALL).unwrap_err()
    ));
    assert!(zero(plane_patch(&patch(), 0.1, 0).unwrap_err()));
    assert!(zero(sphere(Vector::ZERO, 1.0, 0.1, 0).unwrap_err()));
    assert!(zero(cylinder(&cyl(), 0.1, 0).unwrap_err()));
    assert!(zero(sample_mesh(&mesh, 0.1, 0).unwrap_err()));
}

#[test]
fn bad_geometry_is_rejected() {
    // Box: inverted, flat, non-finite; every wall off.
    for inner in [
        Aabb::new(Vector::ONE, Vector::ZERO),
        Aabb::new(Vector::ZERO, vector(1.0, 0.0, 1.0)),
        Aabb::new(Vector::ZERO, vector(1.0, Real::NAN, 1.0)),
    ] {
        assert!(matches!(
            box_container(inner, 0.1, 1, Walls::ALL),
            Err(BoundaryError::InvalidBox { .. })
        ));
    }
    assert!(matches!(
        box_container(unit_box(), 0.1, 1, Walls::NONE),
        Err(BoundaryError::Empty { .. })
    ));
    // Plane: zero or non-finite normal, u along the normal, bad size, non-finite centre.
    let mut p = patch();
    p.normal = Vector::ZERO;
    assert!(matches!(
        plane_patch(&p, 0.1, 1),
        Err(BoundaryError::InvalidVector {
            what: "plane normal",
            ..
        })
    ));
    p.normal = vector(0.0, Real::INFINITY, 1.0);
    assert!(matches!(
        plane_patch(&p, 0.1, 1),
        Err(BoundaryError::InvalidVector { .. })
    ));
    let mut p = patch();
    p.u_axis = vector(0.0, 0.0, -2.0);
    assert!(matches!(
        plane_patch(&p, 0.1, 1),
        Err(BoundaryError::ParallelDirections { .. })
    ));
    let mut p = patch();
    p.size = [1.0, -1.0];
    assert!(matches!(
        plane_patch(&p, 0.1, 1),
        Err(BoundaryError::InvalidLength { .. })
    ));
    let mut p = patch();
    p.center = vector(Real::NAN, 0.0, 0.0);
    assert!(matches!(
        plane_patch(&p, 0.1, 1),
        Err(BoundaryError::InvalidVector { .. })
    ));
    // Sphere: bad or too small radius, non-finite centre.
    for r in BAD_LENGTHS {
        assert!(matches!(
            sphere(Vector::ZERO, r, 0.1, 1),
            Err(BoundaryError::InvalidLength {
                what: "sphere radius",
                ..
            })
        ));
    }
    assert!(matches!(
        sphere(Vector::ZERO, 0.04, 0.1, 1),
        Err(BoundaryError::TooSmall { .. })
    ));
    assert!(matches!(
        sphere(vector(0.0, 0.0, Real::NAN), 1.0, 0.1, 1),
        Err(BoundaryError::InvalidVector { .. })
    ));
    // Cylinder: bad radius/height/axis, too small for the spacing.
    for bad in BAD_LENGTHS {
        let mut c = cyl();
        c.radius = bad;
        assert!(matches!(
            cylinder(&c, 0.1, 1),
            Err(BoundaryError::InvalidLength { .. })
        ));
        let mut c = cyl();
        c.height = bad;
        assert!(matches!(
            cylinder(&c, 0.1, 1),
            Err(BoundaryError::InvalidLength { .. })
        ));
    }
    let mut c = cyl();
    c.axis = Vector::ZERO;
    assert!(matches!(
        cylinder(&c, 0.1, 1),
        Err(BoundaryError::InvalidVector { .. })
    ));
    let mut c = cyl();
    c.height = 0.1;
    assert!(matches!(
        cylinder(&c, 0.1, 1),
        Err(BoundaryError::TooSmall { .. })
    ));
}

#[test]
fn missing_obj_file_names_the_path() {
    let path = PathBuf::from("/nonexistent/dir/missing.obj");
    let err = TriangleMesh::read_obj(&path).unwrap_err();
    assert!(matches!(&err, BoundaryError::Io { path: p, .. } if *p == path));
    assert!(err.to_string().contains("missing.obj"));
}

/// Parses `text` and returns the line and problem of the syntax error.
fn syntax_error(text: &str) -> (usize, ObjProblem) {
    match TriangleMesh::from_obj_str(text) {
        Err(BoundaryError::ObjSyntax {
            line,
            problem,
            path,
        }) => {
            assert_eq!(path, PathBuf::from("<string>"));
            (line, problem)
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

const TETRA: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
const TETRA_FACES: &str = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

#[test]
fn tetrahedron_parses() {
    let mesh = TriangleMesh::from_obj_str(&format!("{TETRA}{TETRA_FACES}")).unwrap();
    assert!((mesh.signed_volume() - 1.0 / 6.0).abs() < 1e-12);
}

#[test]
fn malformed_obj_lines_give_their_line_number() {
    let (line, problem) = syntax_error("# comment\nv 0 0 0\nv 1 x 0\n");
    assert_eq!(line, 3);
    assert_eq!(problem, ObjProblem::UnparsableNumber { token: "x".into() });
    let (line, problem) = syntax_error("v 0 0 0\n\nv 1 2\n");
    assert_eq!(
        (line, problem),
        (3, ObjProblem::MissingCoordinates { count: 2 })
    );
    let (line, problem) = syntax_error("v 0 0 0\nv 1 nan 0\n");
    assert_eq!(line, 2);
    assert!(matches!(problem, ObjProblem::NonFiniteCoordinate { .. }));
    let (line, problem) = syntax_error("v 0 0 0\nv inf 0 0\n");
    assert_eq!(line, 2);
    assert!(matches!(problem, ObjProblem::NonFiniteCoordinate { .. }));
    let (line, problem) = syntax_error(&format!("{TETRA}f 1 2\n"));
    assert_eq!((line, problem), (5, ObjProblem::FaceTooShort { count: 2 }));
    let (line, problem) = syntax_error(&format!("{TETRA}f 1 0 2\n"));
    assert_eq!((line, problem), (5, ObjProblem::ZeroIndex));
    let (line, problem) = syntax_error(&format!("{TETRA}f 1 a 2\n"));
    assert_eq!(line, 5);
    assert!(matches!(problem, ObjProblem::BadFaceVertex { .. }));
    let (line, problem) = syntax_error(&format!("{TETRA}f 1/x/2 2 3\n"));
    assert_eq!(line, 5);
    assert!(matches!(problem, ObjProblem::BadFaceVertex { .. }));
}

#[test]
fn out_of_range_indices_are_rejected() {
    let (line, problem) = syntax_error(&format!("{TETRA}{TETRA_FACES}f 1 2 9\n"));
    assert_eq!(
        (line, problem),
        (
            9,
            ObjProblem::IndexOutOfRange {
                index: 9,
                vertex_count: 4
            }
        )
    );
    // Negative indices count back from the vertices defined so far.
    let (line, problem) = syntax_error(&format!("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n{TETRA}"));
    assert_eq!(
        (line, problem),
        (
            3,
            ObjProblem::IndexOutOfRange {
                index: -3,
                vertex_count: 2
            }
        )
    );
    // The message names the source and the line.
    let err = TriangleMesh::from_obj_str(&format!("{TETRA}f 1 2 9\n")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "<string>:5: vertex index 9 is out of range: 4 vertices defined"
    );
}

#[test]
fn degenerate_meshes_are_rejected() {
    let degenerate = |text: &str| {
        matches!(
            TriangleMesh::from_obj_str(text),
            Err(BoundaryError::DegenerateMesh { .. })
        )
    };
    assert!(degenerate("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")); // 3 vertices
    assert!(degenerate(TETRA)); // no faces
    assert!(degenerate("")); // nothing
    // Flat: a doubled quad encloses no volume.
    assert!(degenerate(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 4 3 2 1\n"
    ));
    // Built in code: bad index, non-finite vertex.
    let v = vec![Vector::ZERO, Vector::X, Vector::Y, Vector::Z];
    assert!(matches!(
        TriangleMesh::new(v.clone(), vec![[0, 1, 7]]),
        Err(BoundaryError::DegenerateMesh { .. })
    ));
    let mut w = v.clone();
    w[2] = vector(0.0, Real::NAN, 0.0);
    assert!(matches!(
        TriangleMesh::new(w, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
        Err(BoundaryError::DegenerateMesh { .. })
    ));
    // sample_mesh checks a mesh whose fields were filled directly.
    let raw = TriangleMesh {
        vertices: v,
        triangles: vec![[0, 1, 9]],
    };
    assert!(matches!(
        sample_mesh(&raw, 0.1, 1),
        Err(BoundaryError::DegenerateMesh { .. })
    ));
}

#[test]
fn obj_error_from_file_names_the_file() {
    let dir = std::env::temp_dir().join(format!("sph-boundary-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.obj");
    std::fs::write(&path, format!("{TETRA}# faces\nf 1 2 3 4 x\n")).unwrap();
    let err = TriangleMesh::read_obj(&path).unwrap_err();
    match &err {
        BoundaryError::ObjSyntax { path: p, line, .. } => {
            assert_eq!(p, &path);
            assert_eq!(*line, 6);
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("broken.obj:6:"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn absurd_resolutions_are_refused_before_allocating() {
    let big = Aabb::new(Vector::ZERO, vector(10.0, 10.0, 10.0));
    let too_many = |e: BoundaryError| matches!(e, BoundaryError::TooManyParticles { .. });
    assert!(too_many(
        box_container(big, 1.0e-4, 3, Walls::ALL).unwrap_err()
    ));
    let mut p = patch();
    p.size = [1.0e3, 1.0e3];
    assert!(too_many(plane_patch(&p, 1.0e-2, 1).unwrap_err()));
    assert!(too_many(
        sphere(Vector::ZERO, 1.0e3, 1.0e-2, 1).unwrap_err()
    ));
    let mut c = cyl();
    c.radius = 1.0e3;
    c.height = 1.0e3;
    assert!(too_many(cylinder(&c, 1.0e-2, 1).unwrap_err()));
    assert!(too_many(sample_mesh(&cube_mesh(), 1.0e-5, 1).unwrap_err()));
}
