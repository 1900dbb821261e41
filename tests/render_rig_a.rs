//! `geartwin render`: the PNG of rig A is the rig. Seen along the shafts
//! (orthographic), the silhouette covers the area of the two gear sections
//! (from the mesher's exact volume over the face width) plus the shafts in
//! their bores, within the rasterisation error of the outline; it lies between
//! the root and tip circles' areas; the cracked tooth is highlighted where the
//! tooth is at the given time; the perspective view is not blank and is shaded.
//! Without any graphics adapter the command fails saying what to install, and
//! the rest of the program still runs.
#![cfg(feature = "render")]

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use geartwin::gear::mesh::analytic_volume_m3;
use geartwin::gear::MeshOptions;
use geartwin::log::rig_geometry::CYLINDER_FACETS;
use serde_json::Value;

fn geartwin(args: &[&str]) -> Output {
    let runtime = std::env::temp_dir().join(format!("geartwin-xdg-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&runtime);
    Command::new(env!("CARGO_BIN_EXE_geartwin"))
        .args(args)
        // A private runtime dir silences Mesa's warning about a missing one.
        .env("XDG_RUNTIME_DIR", &runtime)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geartwin-render-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Renders `scene` with extra `args`; returns the JSON summary and the RGBA image.
fn render(scene: &str, png: &Path, args: &[&str]) -> (Value, Image) {
    let mut all = vec!["render", scene, "--json", "--out", png.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = geartwin(&all);
    assert!(
        out.status.success(),
        "render failed (tools/setup.sh installs Mesa's software rasterisers): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (serde_json::from_slice(&out.stdout).unwrap(), Image::read(png))
}

struct Image {
    width: usize,
    height: usize,
    rgba: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Self {
        let bytes = std::fs::read(path).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut rgba = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut rgba).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgba);
        Image {
            width: info.width as usize,
            height: info.height as usize,
            rgba,
        }
    }

    fn pixels(&self) -> impl Iterator<Item = (usize, usize, [u8; 3])> + '_ {
        self.rgba
            .chunks(4)
            .enumerate()
            .map(|(i, p)| (i % self.width, i / self.width, [p[0], p[1], p[2]]))
    }
}

/// The clear colour as the sRGB target stores it.
fn background() -> [u8; 3] {
    geartwin::log::render::BACKGROUND.map(|c| {
        let s = if c <= 0.0031308 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        (s * 255.0).round() as u8
    })
}

/// Within one unit of the background in every channel (rounding of the sRGB encoding).
fn is_background(c: [u8; 3], bg: [u8; 3]) -> bool {
    c.iter().zip(&bg).all(|(a, b)| (*a as i32 - *b as i32).abs() <= 1)
}

/// The fault colour (235, 90, 20) under any Lambert shade: red well above green and blue.
/// No other part colour comes near (pinion blue, gear and shaft grey, housing tan R/G 1.2).
fn is_fault_orange(c: [u8; 3]) -> bool {
    c[0] as f64 > 1.8 * c[1] as f64 && c[0] as f64 > 3.0 * c[2] as f64 && c[0] > 40
}

fn rig() -> geartwin::scene::Rig {
    geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap()
}

#[test]
fn axial_silhouette_covers_the_gear_sections_and_shafts() {
    let png = tmp("axial.png");
    let (json, img) = render(
        "scenes/rig_a.urdf",
        &png,
        &["--camera", "axial", "--width", "1600", "--height", "1200"],
    );
    let p = json["pixel_size_m"]
        .as_f64()
        .expect("orthographic view has a pixel size");
    let bg = background();
    let covered = img.pixels().filter(|(_, _, c)| !is_background(*c, bg)).count();
    let area = covered as f64 * p * p;

    let rig = rig();
    let n = CYLINDER_FACETS as f64;
    let (mut expected, mut root_area, mut tip_area, mut outline) = (0.0, 0.0, 0.0, 0.0);
    for g in rig.gears() {
        let s = &g.spec;
        let (ra, rf, rb) = (s.tip_radius_m(), s.root_radius_m(), s.bore_radius_m);
        // Section = volume / face width (a prism); the shaft, an inscribed n-gon of
        // the bore radius, fills the bore but for slivers thinner than a pixel.
        let section = analytic_volume_m3(&rig, &s.name, &MeshOptions::default()).unwrap() / s.face_width_m;
        expected += section + 0.5 * n * rb * rb * (2.0 * PI / n).sin();
        root_area += PI * rf * rf;
        tip_area += PI * ra * ra;
        // Outline length bound: per tooth two flanks (involute + fillet, at most
        // 1.5 × the tooth height each), plus the tip and root arcs (< the tip
        // circle) and the sliver edges around the bore (2 × its circumference).
        outline += 2.0 * s.teeth as f64 * 1.5 * (ra - rf) + 2.0 * PI * ra + 4.0 * PI * rb;
    }
    // The toothed rims lie between the root and tip circles (the bores are filled).
    assert!(root_area < area && area < tip_area, "{root_area} < {area} < {tip_area}");
    // A pixel is drawn when its centre is inside: only pixels the outline crosses
    // can be wrong, each by at most one pixel's area; the outline crosses at most
    // √2 pixels per pixel length of it.
    let tolerance = 2f64.sqrt() * outline * p;
    eprintln!("silhouette {area:.6e} m², expected {expected:.6e} m² ± {tolerance:.2e}");
    assert!(
        (area - expected).abs() < tolerance,
        "silhouette {area:.6e} m² vs {expected:.6e} m² ± {tolerance:.2e} ({:.2} %)",
        100.0 * tolerance / expected
    );
}

/// World (x, y) of the fault-coloured pixels' centres (axial view, image up = +y).
fn fault_pixels(json: &Value, img: &Image) -> Vec<(f64, f64)> {
    let p = json["pixel_size_m"].as_f64().unwrap();
    let (tx, ty) = (
        json["target_m"][0].as_f64().unwrap(),
        json["target_m"][1].as_f64().unwrap(),
    );
    img.pixels()
        .filter(|(_, _, c)| is_fault_orange(*c))
        .map(|(u, v, _)| {
            (
                tx + (u as f64 + 0.5 - img.width as f64 / 2.0) * p,
                ty - (v as f64 + 0.5 - img.height as f64 / 2.0) * p,
            )
        })
        .collect()
}

#[test]
fn cracked_tooth_is_highlighted_where_the_pinion_has_turned_it() {
    let rig = geartwin::scene::load(Path::new("scenes/rig_a_cracked.urdf")).unwrap();
    let pinion = rig.gear("pinion").unwrap().spec.clone();
    let cracked: Vec<u32> = geartwin::gear::gear_mesh(&rig, "pinion", &MeshOptions::default())
        .unwrap()
        .faulty_teeth;
    assert_eq!(cracked, [0], "the scene cracks pinion tooth 0");
    let (rf, ra) = (pinion.root_radius_m(), pinion.tip_radius_m());
    // At t = 0 tooth 0's centre line lies on the pitch point (+x from the pinion,
    // rig A sheet); a quarter revolution later (1/120 s at 1800 rpm) the pinion,
    // turning clockwise about +z, has carried it to −y.
    for (time, dir) in [("0", [1.0, 0.0]), ("0.008333333333", [0.0, -1.0])] {
        let png = tmp(&format!("cracked_{time}.png"));
        let (json, img) = render(
            "scenes/rig_a_cracked.urdf",
            &png,
            &["--camera", "axial", "--time", time],
        );
        let px = fault_pixels(&json, &img);
        assert!(px.len() > 100, "t {time}: {} highlighted pixels", px.len());
        // The tooth (its end face, from the hub to the tip) lies in its own sector:
        // within half a tooth pitch (plus a pixel) of its centre line's direction,
        // reaching out to the tip circle.
        let pixel = json["pixel_size_m"].as_f64().unwrap();
        let half_pitch = PI / pinion.teeth as f64;
        let mut reach: f64 = 0.0;
        for (x, y) in &px {
            let r = x.hypot(*y);
            let angle = (y * dir[0] - x * dir[1]).atan2(x * dir[0] + y * dir[1]);
            assert!(angle.abs() < half_pitch + pixel / r, "t {time}: pixel at ({x}, {y})");
            assert!(r < ra + pixel, "t {time}: pixel beyond the tip at r {r}");
            reach = reach.max(r);
        }
        assert!(
            reach > rf + 0.5 * (ra - rf),
            "t {time}: highlight reaches r {reach} only"
        );
    }
    // The healthy rig has no highlighted pixel.
    let png = tmp("healthy_axial.png");
    let (json, img) = render("scenes/rig_a.urdf", &png, &["--camera", "axial"]);
    assert!(fault_pixels(&json, &img).is_empty());
}

#[test]
fn perspective_view_is_not_blank_and_is_shaded() {
    let png = tmp("iso.png");
    let (json, img) = render("scenes/rig_a.urdf", &png, &["--width", "640", "--height", "480"]);
    assert_eq!((img.width, img.height), (640, 480));
    assert!(json["pixel_size_m"].is_null());
    let bg = background();
    let rig_px: Vec<[u8; 3]> = img.pixels().map(|p| p.2).filter(|c| !is_background(*c, bg)).collect();
    let fraction = rig_px.len() as f64 / (640.0 * 480.0);
    // The preset frames the rig with a margin: it fills a good part of the image
    // but not all of it (the corners stay background).
    assert!((0.1..0.9).contains(&fraction), "rig covers {fraction}");
    assert!(is_background(img.pixels().next().unwrap().2, bg));
    // Lambert shading: faces at different angles to the light get different
    // shades, so the rig shows many distinct colours (flat colours would give 4).
    let mut distinct: Vec<[u8; 3]> = rig_px.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert!(distinct.len() > 20, "{} colours", distinct.len());
    // Both gear colours appear: blue pinion (B > R) and grey gear (R ≈ G ≈ B).
    assert!(rig_px.iter().filter(|c| c[2] as i32 > c[0] as i32 + 30).count() > 500);
    assert!(
        rig_px
            .iter()
            .filter(|c| c[0] > 60 && (c[0] as i32 - c[2] as i32).abs() < 20)
            .count()
            > 5000
    );
}

/// Runs `geartwin ARGS` where wgpu finds no adapter: WGPU_BACKEND=dx12 asks
/// for a backend Linux builds of wgpu do not have, as on a machine without any driver.
fn without_adapter(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_geartwin"))
        .args(args)
        .env("WGPU_BACKEND", "dx12")
        .output()
        .unwrap()
}

#[test]
fn without_an_adapter_render_names_the_packages_and_the_rest_still_runs() {
    let png = tmp("none.png");
    let out = without_adapter(&["render", "scenes/rig_a.urdf", "--out", png.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no graphics adapter") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!png.exists());
    // The same environment: simulate (without --frames) and tvms work.
    for args in [
        &[
            "simulate",
            "scenes/rig_a.urdf",
            "--duration",
            "0.01",
            "--settle",
            "0.01",
        ][..],
        &["tvms", "scenes/rig_a.urdf", "--json"][..],
    ] {
        let out = without_adapter(args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // simulate --frames checks for the adapter before the run and says the same.
    let rrd = tmp("none.rrd");
    let out = without_adapter(&[
        "simulate",
        "scenes/rig_a.urdf",
        "--duration",
        "0.01",
        "--frames",
        "2",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("mesa-vulkan-drivers"));
    assert!(!rrd.exists());
}
