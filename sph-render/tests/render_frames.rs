//! Pictures of frames: where discs land, their colours, the colour bar, fixed ranges over a
//! sequence, contact sheets, determinism and the errors.

mod common;

use common::{P, at, distinct_colors, read_png, scratch, write_frame, write_scene};
use sph_render::{
    Axis, BACKGROUND, BAR_PANEL, Bounds, CAPTION, ColorScale, Field, Particles, Projection,
    RenderError, RenderSettings, RunOutput, Style, continuous, render_contact_sheet, render_frame,
    render_frames, shaded, sphere_shade,
};

/// A picture whose particle viewport is 200 x 200 pixels.
const W: u32 = 200 + BAR_PANEL;
const H: u32 = 200 + CAPTION;

fn style(bounds: Bounds, scale: ColorScale) -> Style {
    Style {
        projection: Projection::Orthographic(Axis::Z),
        bounds,
        scale,
        label: "test".into(),
        width: W,
        height: H,
    }
}

/// The expected colour of the pixel (`x`, `y`) of the picture inside a disc of radius `r`
/// pixels centred at (`cx`, `cy`) (picture coordinates) drawn in `base`.
fn disc_pixel(base: [u8; 3], (cx, cy): (f64, f64), r: f64, (x, y): (i64, i64)) -> [u8; 3] {
    let dx = (x as f64 + 0.5 - cx) / r;
    let dy = (cy - (y as f64 + 0.5)) / r;
    shaded(base, sphere_shade(dx, dy))
}

#[test]
fn discs_land_where_the_orthographic_view_puts_them() {
    // Two particles on the diagonal of the unit square, radius 0.05: the framed region is
    // [-0.05, 1.05]^2, fitted into 200 - 2 * 6 = 188 pixels, so 188 / 1.1 pixels per metre
    // about the viewport centre (100, 100).
    let positions = [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
    let values = [0.0, 1.0];
    let particles = Particles {
        positions: &positions,
        values: &values,
        radius: 0.05,
    };
    let bounds = Bounds::of(&positions).unwrap().grown(0.05);
    let scale = ColorScale::Continuous { min: 0.0, max: 1.0 };
    let image = render_frame(&particles, &style(bounds, scale), "t = 0.000 s");
    assert_eq!((image.width(), image.height()), (W, H));

    let ppm = 188.0 / 1.1;
    let r = 0.05 * ppm;
    for (p, value) in positions.iter().zip(values) {
        let cx = 100.0 + (p[0] - 0.5) * ppm;
        let cy = f64::from(CAPTION) + 100.0 - (p[1] - 0.5) * ppm;
        let (x, y) = (cx.floor() as i64, cy.floor() as i64);
        let expected = disc_pixel(continuous(value), (cx, cy), r, (x, y));
        assert_eq!(
            image.pixel(x, y),
            Some(expected),
            "centre of the disc at {p:?}"
        );
        // A pixel just inside the rim, left of the centre, is darker than the centre's.
        let rim = image.pixel((cx - 0.8 * r) as i64, y).unwrap();
        assert_eq!(
            rim,
            disc_pixel(continuous(value), (cx, cy), r, ((cx - 0.8 * r) as i64, y))
        );
        // Just outside the disc: background.
        assert_eq!(image.pixel((cx + r + 2.0) as i64, y), Some(BACKGROUND));
    }
    // Between the two particles and in the corners: nothing drawn.
    assert_eq!(image.pixel(100, i64::from(CAPTION) + 100), Some(BACKGROUND));
    assert_eq!(image.pixel(190, i64::from(CAPTION) + 190), Some(BACKGROUND));
}

#[test]
fn the_colour_bar_runs_from_the_top_colour_to_the_bottom_colour() {
    let positions = [[0.0, 0.0, 0.0]];
    let values = [3.0];
    let particles = Particles {
        positions: &positions,
        values: &values,
        radius: 0.1,
    };
    let bounds = Bounds::of(&positions).unwrap().grown(0.1);
    let image = render_frame(
        &particles,
        &style(bounds, ColorScale::Continuous { min: 2.0, max: 4.0 }),
        "t = 1.000 s",
    );
    let x = i64::from(W - BAR_PANEL) + 18;
    let column: Vec<[u8; 3]> = (0..i64::from(H))
        .map(|y| image.pixel(x, y).unwrap())
        .collect();
    let top = column.iter().position(|c| *c == continuous(1.0));
    let bottom = column.iter().rposition(|c| *c == continuous(0.0));
    let (Some(top), Some(bottom)) = (top, bottom) else {
        panic!("no colour bar in column {x}: {column:?}");
    };
    assert!(bottom > top + 100, "bar from row {top} to {bottom}");
    assert!(column[top..=bottom].iter().all(|c| *c != BACKGROUND));
    // The value 3 is the middle of the range; the disc fills 0.1 m = 94 pixels.
    let c = (100, i64::from(CAPTION) + 100);
    let expected = disc_pixel(
        continuous(0.5),
        (100.0, f64::from(CAPTION) + 100.0),
        94.0,
        c,
    );
    assert_eq!(image.pixel(c.0, c.1), Some(expected));
}

#[test]
fn nearer_particles_cover_farther_ones() {
    // Same x and y; in the view down z the particle at the largest z is nearest, whatever
    // the order of the particles.
    let scale = ColorScale::Continuous { min: 0.0, max: 1.0 };
    let c = (100, i64::from(CAPTION) + 100);
    let centre = (100.0, f64::from(CAPTION) + 100.0);
    for (positions, values) in [
        (
            [[0.5, 0.5, 0.4], [0.5, 0.5, 0.0], [0.5, 0.5, 0.2]],
            [1.0, 0.0, 0.5],
        ),
        (
            [[0.5, 0.5, 0.0], [0.5, 0.5, 0.2], [0.5, 0.5, 0.4]],
            [0.0, 0.5, 1.0],
        ),
        (
            [[0.5, 0.5, 0.0], [0.5, 0.5, 0.4], [0.5, 0.5, 0.2]],
            [0.0, 1.0, 0.5],
        ),
    ] {
        let particles = Particles {
            positions: &positions,
            values: &values,
            radius: 0.1,
        };
        let bounds = Bounds::of(&positions).unwrap().grown(0.1);
        let image = render_frame(&particles, &style(bounds, scale.clone()), "");
        let expected = disc_pixel(continuous(1.0), centre, 94.0, c);
        assert_eq!(image.pixel(c.0, c.1), Some(expected), "{positions:?}");
    }
}

/// A run of `frames` frames, 0.1 s apart: a row of four particles at y = 0 whose speeds are
/// 0, 1, 2 and 1 + k in frame k, and one particle of the second material.
fn sample_run(name: &str, frames: usize) -> std::path::PathBuf {
    let dir = scratch(name);
    write_scene(&dir, 0.05, 10.0);
    for k in 0..frames {
        let mut particles: Vec<P> = (0..4)
            .map(|i| {
                let mut p = at([0.2 * i as f64, 0.0, 0.0]);
                let speed = if i == 3 { 1.0 + k as f64 } else { i as f64 };
                p.velocity = [speed, 0.0, 0.0];
                p
            })
            .collect();
        let mut honey = at([0.3, 0.4 + 0.05 * k as f64, 0.0]);
        honey.material = 1;
        honey.density = 1414.0;
        particles.push(honey);
        write_frame(&dir, k, 0.1 * k as f64, &particles);
    }
    dir
}

fn settings(field: Field) -> RenderSettings {
    RenderSettings {
        field,
        projection: Projection::Orthographic(Axis::Z),
        width: 320,
        height: 240,
        range: None,
    }
}

#[test]
fn a_sequence_keeps_one_colour_range_and_one_view() {
    let dir = sample_run("sequence", 3);
    let run = RunOutput::open(&dir).unwrap();
    let frames = run.every(1);
    let out = dir.join("render");
    let written = render_frames(&run, &frames, &settings(Field::Speed), &out).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        ["frame_00000.png", "frame_00001.png", "frame_00002.png"]
    );
    let images: Vec<(u32, u32, Vec<u8>)> = written.iter().map(|p| read_png(p)).collect();
    for (w, h, data) in &images {
        assert_eq!((*w, *h), (320, 240));
        assert!(distinct_colors(data) > 20, "a picture with content");
    }
    // The particle of speed 1 at x = 0.2 has the same colour in every frame (the range is
    // that of all three frames, 0 to 3); its fourth neighbour changes colour.
    let pixel = |data: &[u8], x: usize, y: usize| {
        let i = 3 * (y * 320 + x);
        [data[i], data[i + 1], data[i + 2]]
    };
    // Find the centre of the particle at x = 0.2 from the first picture: scan the row of
    // the particles (the lowest row of discs) for the colour band of speed 1.
    let row_of = |data: &[u8]| {
        (0..240)
            .rev()
            .find(|&y| (0..216).any(|x| pixel(data, x, y) != BACKGROUND))
            .unwrap()
    };
    let y = row_of(&images[0].2) - 8;
    let samples: Vec<Vec<[u8; 3]>> = images
        .iter()
        .map(|(_, _, data)| (0..216).map(|x| pixel(data, x, y)).collect())
        .collect();
    assert_eq!(
        samples[0][..165],
        samples[2][..165],
        "the first three discs keep their colours"
    );
    assert_ne!(
        samples[0][165..],
        samples[2][165..],
        "the fourth disc changes colour"
    );

    // Byte-identical when drawn again.
    let again = render_frames(&run, &frames, &settings(Field::Speed), &dir.join("again")).unwrap();
    for (a, b) in written.iter().zip(&again) {
        assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    }
}

#[test]
fn a_given_range_fixes_the_colours() {
    let dir = sample_run("range", 1);
    let run = RunOutput::open(&dir).unwrap();
    let frame = run.frame(0).unwrap();
    let mut s = settings(Field::Speed);
    s.range = Some((0.0, 1.0));
    let a = render_frames(&run, &[frame], &s, &dir.join("a")).unwrap();
    s.range = Some((0.0, 4.0));
    let b = render_frames(&run, &[frame], &s, &dir.join("b")).unwrap();
    assert_ne!(read_png(&a[0]).2, read_png(&b[0]).2);
    s.range = Some((2.0, 2.0));
    let err = render_frames(&run, &[frame], &s, &dir.join("c")).unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::InvalidOption {
                option: "--range",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn fields_come_from_the_frames_and_the_scene() {
    let dir = sample_run("fields", 1);
    let run = RunOutput::open(&dir).unwrap();
    let frame = run.frame(0).unwrap();
    let speed = run.load(frame, &Field::Speed).unwrap();
    assert_eq!(speed.values, [0.0, 1.0, 2.0, 1.0, 0.0]);
    assert_eq!(speed.time, Some(0.0));
    // Water at 1000 of 1000 kg/m^3, honey at 1414 of 1400.
    let error = run.load(frame, &Field::DensityError).unwrap();
    assert!(error.values[..4].iter().all(|e| e.abs() < 1e-12));
    assert!((error.values[4] - 0.01).abs() < 1e-6, "{:?}", error.values);
    let material = run.load(frame, &Field::Material).unwrap();
    assert_eq!(material.values, [0.0, 0.0, 0.0, 0.0, 1.0]);
    let viscosity = run
        .load(frame, &Field::parse("viscosity").unwrap())
        .unwrap();
    assert!((viscosity.values[4] - 4e-3).abs() < 1e-9);
    let vx = run.load(frame, &Field::parse("vx").unwrap()).unwrap();
    assert_eq!(vx.values, speed.values);
}

#[test]
fn a_frame_without_a_time_takes_it_from_the_frame_rate() {
    let dir = sample_run("fps", 1);
    let bytes = common::frame_bytes(0.7, &[at([0.0; 3])]);
    let text = String::from_utf8_lossy(&bytes);
    let line = text
        .lines()
        .find(|l| l.starts_with("comment time"))
        .unwrap();
    let start = text.find(line).unwrap();
    let mut stripped = bytes[..start].to_vec();
    stripped.extend_from_slice(&bytes[start + line.len() + 1..]);
    std::fs::write(dir.join("frames/frame_00003.ply"), stripped).unwrap();
    let run = RunOutput::open(&dir).unwrap();
    let loaded = run.load(run.frame(3).unwrap(), &Field::Speed).unwrap();
    // scene.json says 10 frames per second.
    assert_eq!(loaded.time, Some(0.3));
}

#[test]
fn materials_get_one_colour_each() {
    let dir = sample_run("materials", 1);
    let run = RunOutput::open(&dir).unwrap();
    let frames = run.every(1);
    let written = render_frames(&run, &frames, &settings(Field::Material), &dir.join("m")).unwrap();
    let (_, _, data) = read_png(&written[0]);
    let colors: Vec<[u8; 3]> = data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    // Every pixel of a disc is its material's colour times a shade of the sphere.
    let shades_of = |base: [u8; 3]| {
        (0..40)
            .flat_map(|i| (0..40).map(move |j| (i as f64 / 40.0 - 0.5, j as f64 / 40.0 - 0.5)))
            .map(|(dx, dy)| shaded(base, sphere_shade(dx, dy)))
            .collect::<Vec<_>>()
    };
    for k in 0..2 {
        let shades = shades_of(sph_render::category(k));
        assert!(
            colors.iter().any(|c| shades.contains(c)),
            "material {k} drawn"
        );
    }
}

#[test]
fn a_contact_sheet_holds_the_frames_it_names() {
    let dir = sample_run("sheet", 8);
    let run = RunOutput::open(&dir).unwrap();
    let frames = run.spread(6);
    let indices: Vec<usize> = frames.iter().map(|f| f.index).collect();
    assert_eq!(indices, [0, 1, 3, 4, 6, 7]);
    let mut s = settings(Field::Speed);
    s.width = 900;
    s.height = 500;
    let path = dir.join("render/sheet.png");
    render_contact_sheet(&run, &frames, &s, &path).unwrap();
    let (w, h, data) = read_png(&path);
    assert_eq!((w, h), (900, 500));
    // A 3 x 2 grid in the 796 x 480 pixels left of the colour bar: every tile has discs.
    let (tile_w, tile_h) = ((900 - BAR_PANEL) / 3, (500 - CAPTION) / 2);
    for k in 0..6u32 {
        let (left, top) = (tile_w * (k % 3), CAPTION + tile_h * (k / 3));
        let lit = (top + 20..top + tile_h - 2)
            .flat_map(|y| (left + 2..left + tile_w - 2).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let i = 3 * (y as usize * 900 + x as usize);
                let c = [data[i], data[i + 1], data[i + 2]];
                c != BACKGROUND && c != sph_render::TEXT
            })
            .count();
        assert!(lit > 100, "tile {k} has {lit} lit pixels");
    }
}

#[test]
fn errors_name_the_file_and_the_reason() {
    let dir = scratch("errors");
    let err = RunOutput::open(&dir).unwrap_err();
    assert!(matches!(err, RenderError::NoFrames { .. }), "{err}");
    assert!(
        err.to_string().contains("frames") && err.to_string().contains("no frame_"),
        "{err}"
    );
    std::fs::remove_dir(dir.join("frames")).unwrap();
    let err = RunOutput::open(&dir).unwrap_err().to_string();
    assert!(err.contains("does not exist"), "{err}");
    let err = RunOutput::open(dir.join("nowhere"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("nowhere") && err.contains("not a folder"),
        "{err}"
    );

    let dir = sample_run("errors-run", 2);
    let run = RunOutput::open(&dir).unwrap();
    let err = run.frame(5).unwrap_err().to_string();
    assert!(
        err.contains("no frame 5") && err.contains("0 to 1"),
        "{err}"
    );
    let err = render_frames(
        &run,
        &run.every(1),
        &settings(Field::Temperature),
        &dir.join("t"),
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, RenderError::MissingField { .. }));
    assert!(
        text.contains("frame_00000.ply") && text.contains("`temperature`"),
        "{text}"
    );
    assert!(
        text.contains("viscosity"),
        "lists the fields there are: {text}"
    );
    assert!(
        !dir.join("t").exists(),
        "nothing is written before the frames are checked"
    );
    let err = Field::parse("shear rate").unwrap_err().to_string();
    assert!(
        err.contains("--color") && err.contains("shear rate"),
        "{err}"
    );
    let mut s = settings(Field::Speed);
    s.width = 10;
    let err = render_frames(&run, &run.every(1), &s, &dir.join("w"))
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("--width") && err.contains("10 pixels"),
        "{err}"
    );

    // The density error without scene.json names the missing file.
    std::fs::remove_file(dir.join("scene.json")).unwrap();
    let run = RunOutput::open(&dir).unwrap();
    let err = run
        .load(run.frame(0).unwrap(), &Field::DensityError)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("scene.json") && err.contains("rest density"),
        "{err}"
    );
    // A broken PLY file names itself.
    std::fs::write(dir.join("frames/frame_00001.ply"), b"not a ply").unwrap();
    let err = run
        .load(run.frame(1).unwrap(), &Field::Speed)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("frame_00001.ply") && err.contains("PLY"),
        "{err}"
    );
}
