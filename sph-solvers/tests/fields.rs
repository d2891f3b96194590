//! The field list of `FluidParticles`: appending, length checks and reordering reach every
//! field, built-in and extra (scalar, vector, tensor), so a field added to the list that one of
//! them forgets fails here.

use sph_kernels::math::{Matrix, Real, Vector};
use sph_solvers::{
    ExtraValue, FieldKey, FieldValue, FieldVisitor, FieldVisitorMut, FluidParticle, FluidParticles,
    SolverError,
};

const N: u32 = 11;

/// A particle whose every built-in value depends on its id.
fn particle(id: u32) -> FluidParticle {
    let x = id as Real;
    FluidParticle {
        id: 1000 + id,
        material: 3 * id as u16,
        position: Vector::new(x, 2.0 * x, -x),
        velocity: Vector::new(-x, 0.5, x * x),
        acceleration: Vector::new(0.25, x, 3.0 * x),
        density: 1000.0 + x,
        pressure: 5.0 * x,
        mass: 0.001 * (x + 1.0),
        rest_density: 990.0 - x,
        viscosity: 1e-6 * (x + 2.0),
    }
}

/// The extra fields' keys, one of each type.
struct Keys {
    temperature: FieldKey<Real>,
    normal: FieldKey<Vector>,
    strain_rate: FieldKey<Matrix>,
}

/// Particles of the ids `order`, in that order, with one extra field of each type whose values
/// depend on the id too. The scalar field exists before the particles are pushed, the others
/// are added after, so both ways of sizing an extra field are covered.
fn particles(order: &[u32]) -> (FluidParticles, Keys) {
    let mut f = FluidParticles::default();
    let temperature = f.insert_field("temperature", 0.0).expect("new name");
    for &id in order {
        f.push_particle(particle(id));
    }
    let normal = f.insert_field("normal", Vector::X).expect("new name");
    let strain_rate = f
        .insert_field("strain_rate", Matrix::ZERO)
        .expect("new name");
    for (i, &k) in order.iter().enumerate() {
        let x = k as Real;
        f.field_mut(temperature).expect("key")[i] = 300.0 + x;
        f.field_mut(normal).expect("key")[i] = Vector::new(x, -x, 1.0);
        f.field_mut(strain_rate).expect("key")[i] =
            Matrix::from_cols_array(&[x, 1.0, 2.0, 3.0, -x, 4.0, 5.0, 6.0, x * x]);
    }
    let keys = Keys {
        temperature,
        normal,
        strain_rate,
    };
    (f, keys)
}

/// Every field's name and length, in visiting order.
struct Lengths(Vec<(String, usize)>);

impl FieldVisitor for Lengths {
    type Error = ();
    fn visit<T: FieldValue>(&mut self, name: &str, values: &[T]) -> Result<(), ()> {
        self.0.push((name.to_string(), values.len()));
        Ok(())
    }
}

fn lengths(f: &FluidParticles) -> Vec<(String, usize)> {
    let mut v = Lengths(Vec::new());
    f.for_each_field(&mut v).expect("infallible");
    v.0
}

/// Names of fields whose values are not pairwise distinct (a field with repeated values would
/// hide a forgotten reordering).
struct Repeated(Vec<String>);

impl FieldVisitor for Repeated {
    type Error = ();
    fn visit<T: FieldValue>(&mut self, name: &str, values: &[T]) -> Result<(), ()> {
        let repeated = values
            .iter()
            .enumerate()
            .any(|(i, a)| values[..i].contains(a));
        if repeated {
            self.0.push(name.to_string());
        }
        Ok(())
    }
}

/// Removes the last value of the field called `name`.
struct Shorten<'a>(&'a str);

impl FieldVisitorMut for Shorten<'_> {
    type Error = ();
    fn visit<T: FieldValue>(&mut self, name: &str, values: &mut Vec<T>) -> Result<(), ()> {
        if name == self.0 {
            values.pop();
        }
        Ok(())
    }
}

/// A shuffle of `0..N` (7 and 11 are coprime) that moves every particle.
fn shuffle() -> Vec<u32> {
    (0..N).map(|k| (7 * k + 3) % N).collect()
}

#[test]
fn push_appends_to_every_field() {
    let (mut f, _) = particles(&(0..N).collect::<Vec<_>>());
    f.push(99, 1, Vector::ONE, Vector::ZERO, 0.1, 1000.0, 1e-6);
    f.check_lengths().expect("consistent");
    let all = lengths(&f);
    // Every built-in field, then the three extra ones, each with one entry per particle.
    assert_eq!(all.len(), FluidParticles::BUILT_IN_FIELDS.len() + 3);
    for (k, name) in FluidParticles::BUILT_IN_FIELDS.iter().enumerate() {
        assert_eq!(all[k].0, *name);
    }
    assert!(all.iter().all(|(_, len)| *len == N as usize + 1), "{all:?}");
    // The appended particle starts at rest, its extra fields at zero.
    let last = f.len() - 1;
    assert_eq!(f.density[last], 1000.0);
    assert_eq!(f.pressure[last], 0.0);
    assert_eq!(f.acceleration[last], Vector::ZERO);
    assert_eq!(f.scalar("temperature").expect("field")[last], 0.0);
    assert_eq!(f.vectors[0].values[last], Vector::ZERO);
    assert_eq!(f.tensors[0].values[last], Matrix::ZERO);
}

#[test]
fn check_lengths_and_permute_name_every_short_field() {
    let (f, _) = particles(&(0..N).collect::<Vec<_>>());
    for (name, _) in lengths(&f) {
        let mut broken = f.clone();
        broken
            .for_each_field_mut(&mut Shorten(&name))
            .expect("infallible");
        let short = N as usize - 1;
        // Shortening `position` shortens the particle count instead: every other field is long.
        let field = match broken.check_lengths() {
            Err(SolverError::FieldLength { field, .. }) => field,
            other => panic!("{name}: {other:?}"),
        };
        if name == "position" {
            assert_eq!(broken.len(), short);
            assert_eq!(field, "id");
        } else {
            assert_eq!(field, name);
        }
        let before = broken.clone();
        let perm: Vec<u32> = (0..broken.len() as u32).rev().collect();
        assert!(broken.permute(&perm).is_err(), "{name}");
        assert_eq!(
            broken, before,
            "{name}: a refused permutation changed nothing"
        );
    }
}

#[test]
fn permute_moves_every_field() {
    let perm = shuffle();
    let (mut f, keys) = particles(&(0..N).collect::<Vec<_>>());
    let mut repeated = Repeated(Vec::new());
    f.for_each_field(&mut repeated).expect("infallible");
    assert!(
        repeated.0.is_empty(),
        "fields with repeated values: {:?}",
        repeated.0
    );
    // The same particles pushed in the permuted order: what every field must hold afterwards.
    let (expected, _) = particles(&perm);
    f.permute(&perm).expect("a permutation");
    assert_eq!(f, expected);
    // The keys still find their fields, which moved with the particles.
    assert_eq!(
        f.field(keys.temperature).expect("key")[0],
        300.0 + perm[0] as Real
    );
    assert_eq!(f.field(keys.normal).expect("key")[1].x, perm[1] as Real);
    assert_eq!(
        f.field(keys.strain_rate).expect("key")[2].x_axis.x,
        perm[2] as Real
    );
}

#[test]
fn permute_round_trip_restores_every_field() {
    let (original, _) = particles(&(0..N).collect::<Vec<_>>());
    let perm = shuffle();
    let inverse = sph_neighbors::invert_permutation(&perm).expect("a permutation");
    let mut f = original.clone();
    f.permute(&perm).expect("a permutation");
    assert_ne!(f, original);
    f.permute(&inverse).expect("a permutation");
    assert_eq!(f, original);
}

#[test]
fn invalid_permutations_change_nothing() {
    let (f, _) = particles(&(0..N).collect::<Vec<_>>());
    let mut repeated: Vec<u32> = (0..N).collect();
    repeated[3] = 4;
    let out_of_range: Vec<u32> = (1..=N).collect();
    let short: Vec<u32> = (0..N - 1).collect();
    for perm in [repeated, out_of_range, short] {
        let mut g = f.clone();
        assert!(g.permute(&perm).is_err(), "{perm:?}");
        assert_eq!(g, f);
    }
}

fn insert<T: ExtraValue>(
    f: &mut FluidParticles,
    name: &'static str,
) -> Result<FieldKey<T>, String> {
    f.insert_field(name, T::ZERO).map_err(|e| e.to_string())
}

#[test]
fn extra_fields_are_found_by_key_and_by_name() {
    let (mut f, keys) = particles(&(0..N).collect::<Vec<_>>());
    // Inserting again keeps the field and its values.
    let again = f
        .insert_field("temperature", -1.0)
        .expect("same name and type");
    assert_eq!(again, keys.temperature);
    assert_eq!(f.scalar("temperature").expect("field")[0], 300.0);
    assert_eq!(f.field_key::<Vector>("normal"), Some(keys.normal));
    assert_eq!(f.field_key::<Real>("normal"), None);
    // The name-based layer and the keys see the same field.
    f.scalar_mut_or_insert("temperature", 0.0)[4] = 7.5;
    assert_eq!(f.field(keys.temperature).expect("key")[4], 7.5);
    let created = f.scalar_mut_or_insert("shear_rate", 2.0).len();
    assert_eq!(created, N as usize);
    let key = f.field_key::<Real>("shear_rate").expect("created by name");
    assert!(f.field(key).expect("key").iter().all(|&x| x == 2.0));
    // A name belongs to one field.
    let e = insert::<Real>(&mut f, "density").expect_err("built-in");
    assert!(e.contains("`density`") && e.contains("built-in"), "{e}");
    let e = insert::<Matrix>(&mut f, "normal").expect_err("a vector field");
    assert!(e.contains("`normal`") && e.contains("vector"), "{e}");
    let e = insert::<Vector>(&mut f, "temperature").expect_err("a scalar field");
    assert!(e.contains("scalar"), "{e}");
    // A key of another storage finds nothing there.
    assert!(FluidParticles::default().field(keys.strain_rate).is_none());
}
