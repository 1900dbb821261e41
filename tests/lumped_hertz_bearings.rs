//! Rig A's lumped models on Hertzian ball bearings (`lumped::ball_bearing`):
//! the tangent linearisation against the linear model with that stiffness,
//! the static deflection against the ball sum, the response to the mesh
//! excitation, and the ball-pass line of a turning cage.

mod common;
#[path = "common/hertz.rs"]
mod hertz;

use std::f64::consts::TAU;

use geartwin::lumped::ball_bearing::deflection_under;
use geartwin::lumped::{
    lumped12_from_rig, modes, simulate, static_equilibrium, Lumped18, Lumped6, Lumped8, LumpedError, LumpedModel,
    Modes, SimOptions, SpatialPair, StaticOptions,
};
use geartwin::scene::Rig;
use geartwin::stiffness::TvmsOptions;
use hertz::{ball_set_tangent, rig_a_hertz, with_bearings, Law, K_C, N_BALLS};
use nalgebra::Matrix2;

/// Rig A's output sample rate, Hz.
const FS: f64 = 25_600.0;

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The tangent model's elastic modes (`hertz`) are the linear model's
/// (`linear`, bearings at the tangent stiffness), `count` of them. 0.5 %
/// (the brief's figure): both are one eigenproblem, so a wrong linearisation
/// shows (the secant F/δ is 2/3 of the tangent: bearing modes 18 % low).
fn assert_same_modes(what: &str, hertz: &Modes, linear: &Modes, count: usize) {
    let (fh, fl) = (hertz.elastic_frequencies_hz(), linear.elastic_frequencies_hz());
    assert_eq!((fh.len(), fl.len()), (count, count), "{what}: elastic modes");
    for (a, b) in fh.iter().zip(&fl) {
        eprintln!("{what} mode: Hertz tangent {a:.2} Hz, linear {b:.2} Hz");
        assert!((a / b - 1.0).abs() < 0.005, "{what}: {a} vs {b} Hz");
    }
}

#[test]
fn the_tangent_model_has_the_modes_of_the_linear_model_with_the_hertz_tangent_stiffness() {
    let tvms = TvmsOptions::default();
    // Conjugate contact: its approach does not depend on the supports (the
    // extended contact's tilted corners do, slightly, through x).
    let mut hertz = Lumped6::from_rig(&rig_a_hertz("rig_a_hertz", None), "main", &tvms).unwrap();
    hertz.mesh.set_corner_contact(false);
    let s = static_equilibrium(&hertz, &StaticOptions::default()).unwrap();
    assert!(s.converged, "static iteration: {} steps", s.iterations);
    // The static bearing load is the mesh force F = T_p/R_bp along the LOA;
    // with a ball on the load line (ball 6 at 270° below the pinion, ball 2 at
    // 90° above the gear) F = k_c δ^{3/2} Σ_{cos>0} cos^{5/2}: 1 + 2 cos^{5/2} 45°.
    let load = 40.0 / hertz.mesh.pinion_base_radius_m;
    let delta = (load / (K_C * (1.0 + 2.0 * 0.5f64.sqrt().powf(2.5)))).powf(2.0 / 3.0);
    eprintln!(
        "F {load:.1} N: static y_p {:.4} µm, y_g {:.4} µm, ball sum {:.4} µm ({} iterations)",
        s.q[1] * 1e6,
        s.q[4] * 1e6,
        delta * 1e6,
        s.iterations
    );
    // 1e-6: the iteration's 1e-12 of the whole state (θ_p ~100× y_p).
    assert!((-s.q[1] / delta - 1.0).abs() < 1e-6 && (s.q[4] / delta - 1.0).abs() < 1e-6);
    // The linear model whose bearings have the Hertz tangent stiffness there
    // (off-diagonal terms vanish by the ball set's symmetry about the LOA).
    let (kp, kg) = (ball_set_tangent([s.q[0], s.q[1]]), ball_set_tangent([s.q[3], s.q[4]]));
    assert!(kp[(0, 1)].abs() < 1e-9 * kp[(1, 1)] && kg[(0, 1)].abs() < 1e-9 * kg[(1, 1)]);
    eprintln!(
        "tangent stiffness: pinion {:.4e} / {:.4e} N/m, gear {:.4e} / {:.4e} N/m (x / y)",
        kp[(0, 0)],
        kp[(1, 1)],
        kg[(0, 0)],
        kg[(1, 1)]
    );
    let tangent = move |b: &str| {
        let k = if b == "pinion_bearing" { kp } else { kg };
        Law::Linear([k[(0, 0)], k[(1, 1)]])
    };
    let linear = with_bearings("rig_a.urdf", "rig_a_hertz_tangent", &tangent, &[]);
    let mut lin = Lumped6::from_rig(&linear, "main", &tvms).unwrap();
    lin.mesh.set_corner_contact(false);
    assert_same_modes("lumped6", &modes(&hertz).unwrap(), &modes(&lin).unwrap(), 5);

    // The response to the mesh excitation: bounded, and its mean DTE is the
    // static one at the mean stiffness, F/k̄, within the stiffness ripple's
    // Jensen spread F/k_min − F/k_max (as for rig A's linear bearings: the
    // approach does not depend on the supports, which carry F in series).
    let sim = simulate(&hertz, &SimOptions::new(0.1, FS)).unwrap();
    let dte = sim.channel("dte").unwrap();
    let acc_y = sim.channel("acc_y").unwrap();
    assert!(dte.iter().chain(acc_y).all(|v| v.is_finite()));
    let n = 23 * 256;
    let (lo, hi) = (0..n)
        .map(|i| hertz.mesh.stiffness_at(TAU * i as f64 / n as f64))
        .fold((f64::MAX, f64::MIN), |(lo, hi), k| (lo.min(k), hi.max(k)));
    let (got, want) = (mean(dte), load / hertz.mesh.mean_stiffness_n_per_m);
    let ripple = load / lo - load / hi;
    let peak = dte.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!("mean DTE {got:e} m, F/k̄ {want:e} m, ripple {ripple:e} m, peak {peak:e} m");
    assert!((got - want).abs() < ripple, "mean DTE {got:e} vs {want:e}");
    // And the tangent model's: the bearings vibrate by ~0.1 µm about their
    // 26 µm static deflection, so the law's curvature moves the means by
    // O((a/δ)²) ~ 1e-5: 0.1 %.
    let lin_sim = simulate(&lin, &SimOptions::new(0.1, FS)).unwrap();
    let lin_mean = mean(lin_sim.channel("dte").unwrap());
    eprintln!("mean DTE: Hertz {got:e} m, tangent model {lin_mean:e} m");
    assert!(
        (got / lin_mean - 1.0).abs() < 1e-3,
        "mean DTE {got:e} vs tangent model {lin_mean:e}"
    );
    // Bounded: the approach never exceeds the static one at the softest mesh
    // stiffness by more than the ripple (a resonant build-up would).
    assert!(peak < load / lo + ripple, "peak DTE {peak:e}");
}

#[test]
fn lumped8_linearises_its_hertzian_bearings_at_the_static_load() {
    // Seed 002's drive train (motor and load on couplings), frictionless, with
    // its bearings Hertzian: the static solution meets the ball sum and the
    // modes are those of the linear 8-DOF model with the tangent stiffness.
    let file = "seed002_mohammed.urdf";
    let frictionless = [(
        r#"friction_coefficient="0.06""#,
        r#"friction_coefficient="0""#.to_string(),
    )];
    let rig = with_bearings(file, "seed002_hertz", &|_| Law::Hertz(None), &frictionless);
    let tvms = TvmsOptions::default();
    let m8 = Lumped8::from_rig(&rig, "main", &tvms).unwrap();
    let s = static_equilibrium(&m8, &StaticOptions::default()).unwrap();
    assert!(s.converged);
    let load = m8.params.pair.operating.pinion_torque_nm / m8.pair.mesh.pinion_base_radius_m;
    let u = deflection_under(&m8.pair.ball_bearings()[0], &Matrix2::zeros(), [0.0, -load], 0.0).unwrap();
    eprintln!(
        "lumped8 static y_p {:.4} µm, ball sum {:.4} µm",
        s.q[1] * 1e6,
        u[1] * 1e6
    );
    assert!((s.q[1] / u[1] - 1.0).abs() < 1e-6, "y_p {} vs {}", s.q[1], u[1]);
    let (kp, kg) = (ball_set_tangent([s.q[0], s.q[1]]), ball_set_tangent([s.q[3], s.q[4]]));
    let tangent = move |b: &str| {
        let k = if b == "input_bearing" { kp } else { kg };
        Law::Linear([k[(0, 0)], k[(1, 1)]])
    };
    let lin_rig = with_bearings(file, "seed002_hertz_tangent", &tangent, &frictionless);
    let l8 = Lumped8::from_rig(&lin_rig, "main", &tvms).unwrap();
    assert_same_modes("lumped8", &modes(&m8).unwrap(), &modes(&l8).unwrap(), 7);
}

/// A spatial model's constructor from a rig.
type SpatialFromRig = fn(&Rig, &str, &TvmsOptions) -> Result<SpatialPair, LumpedError>;

/// A spatial model on a shipped scene: the scene, one text change to it,
/// the constructor and the number of elastic modes.
struct SpatialCase {
    what: &'static str,
    file: &'static str,
    change: (&'static str, &'static str),
    build: SpatialFromRig,
    elastic_modes: usize,
}

#[test]
fn the_spatial_models_linearise_their_hertzian_bearings_at_the_static_load() {
    // lumped12 on seed 002's 12-DOF rig (bearings on ground at ±30 mm,
    // frictionless) and lumped18 on seed 003 (bearings on 20 kg housings at
    // ±0.15 m; its crack over the whole face, so that the mesh load stays
    // symmetric across it): each bearing carries half the mesh force (lever
    // rule), its static deflection (x + z ψ − X, y + z φ − Y) is the ball
    // sum's, and the modes are those of the linear model with each bearing
    // at its tangent stiffness there.
    let cases = [
        SpatialCase {
            what: "lumped12",
            file: "seed002_mohammed_12dof.urdf",
            change: (r#"friction_coefficient="0.06""#, r#"friction_coefficient="0""#),
            build: lumped12_from_rig,
            elastic_modes: 11,
        },
        SpatialCase {
            what: "lumped18",
            file: "seed003_nonuniform.urdf",
            change: (r#"width_fraction="0.5""#, r#"width_fraction="1""#),
            build: Lumped18::from_rig,
            elastic_modes: 17,
        },
    ];
    let tvms = TvmsOptions {
        slices: Some(10),
        ..TvmsOptions::default()
    };
    for case in cases {
        let (what, file, build) = (case.what, case.file, case.build);
        let change = [(case.change.0, case.change.1.to_string())];
        let rig = with_bearings(file, &format!("{what}_hertz"), &|_| Law::Hertz(None), &change);
        let m = build(&rig, "main", &tvms).unwrap();
        assert_eq!(m.ball_bearings().len(), 4);
        let s = static_equilibrium(&m, &StaticOptions::default()).unwrap();
        assert!(s.converged, "{what}: static iteration");
        let names = m.dof_names();
        let q = |n: &str| names.iter().position(|x| x == n).map_or(0.0, |i| s.q[i]);
        let mut tangents = Vec::new();
        let mut shaft_count = [0, 0];
        for b in m.ball_bearings() {
            let (side, j) = (["p", "g"][b.shaft], shaft_count[b.shaft] + 1);
            shaft_count[b.shaft] += 1;
            let (hx, hy) = (q(&format!("X_{side}{j}")), q(&format!("Y_{side}{j}")));
            let u = [
                q(&format!("x_{side}")) + b.z_m * q(&format!("psi_{side}")) - hx,
                q(&format!("y_{side}")) + b.z_m * q(&format!("phi_{side}")) - hy,
            ];
            let want = b.static_deflection_m();
            eprintln!(
                "{what} `{}`: static deflection {:.4} µm, lever rule {:.4} µm",
                b.law.name,
                u[1] * 1e6,
                want[1] * 1e6
            );
            // 1e-5: the static iteration's 1e-12 of the whole state.
            assert!((u[1] / want[1] - 1.0).abs() < 1e-5, "{what} `{}`", b.law.name);
            tangents.push((b.law.name.clone(), ball_set_tangent(u)));
        }
        let tangent = move |name: &str| {
            let k = tangents.iter().find(|(n, _)| n == name).map(|(_, k)| *k).unwrap();
            Law::Linear([k[(0, 0)], k[(1, 1)]])
        };
        let lin_rig = with_bearings(file, &format!("{what}_hertz_tangent"), &tangent, &change);
        let lin = build(&lin_rig, "main", &tvms).unwrap();
        assert_same_modes(what, &modes(&m).unwrap(), &modes(&lin).unwrap(), case.elastic_modes);
    }
}

#[test]
fn a_turning_cage_puts_a_line_at_the_ball_pass_frequency() {
    // Seed 001's bearing on rig A's pinion: 8 balls of 4.76 mm on an 18 mm
    // pitch circle at 30 Hz: f_c = 30 (1 − 4.76/18)/2 = 11.03 Hz, ball pass
    // 88.3 Hz. The ball set's stiffness repeats every ball pitch of the cage,
    // so under the constant mesh force the pinion's centre moves at N f_c.
    // Far below the support's mode (~3.5 kHz) the motion is quasi-static: its
    // amplitude U is the first Fourier coefficient of the static deflection
    // over one ball pitch, and the acceleration line reads (2π N f_c)² U.
    let bpf = N_BALLS as f64 * 30.0 * 0.5 * (1.0 - 4.76 / 18.0);
    let tvms = TvmsOptions::default();
    // Conjugate contact: nothing but the cage moves the pinion across the line
    // of action (the extended contact's tilted corners push along x too).
    let mut turning = Lumped6::from_rig(&rig_a_hertz("rig_a_hertz_cage", Some("18 mm")), "main", &tvms).unwrap();
    let mut held = Lumped6::from_rig(&rig_a_hertz("rig_a_hertz_held", None), "main", &tvms).unwrap();
    turning.mesh.set_corner_contact(false);
    held.mesh.set_corner_contact(false);
    let b = &turning.ball_bearings()[0][0];
    assert!((b.ball_pass_frequency_hz(30.0) - bpf).abs() < 1e-9);

    let load = 40.0 / turning.mesh.pinion_base_radius_m;
    let k = 64;
    let mut coefficient = [(0.0, 0.0); 2];
    for j in 0..k {
        // Cage angles over one ball pitch: shaft angle ψ = θ_c / cage ratio.
        let phase = TAU * j as f64 / k as f64;
        let psi = phase / N_BALLS as f64 / b.cage_ratio;
        let u = deflection_under(std::slice::from_ref(b), &Matrix2::zeros(), [0.0, -load], psi).unwrap();
        for (c, ui) in coefficient.iter_mut().zip(u) {
            c.0 += ui * phase.cos();
            c.1 += ui * phase.sin();
        }
    }
    let amplitude_m = coefficient.map(|(re, im)| 2.0 * re.hypot(im) / k as f64);
    let want = amplitude_m.map(|u| (TAU * bpf).powi(2) * u);

    // 1 s: 88 ball passes, 1 Hz resolution. Searched within ±3 Hz: the mesh
    // harmonics' steps fold down from above 12.8 kHz onto multiples of 10 Hz
    // (gcd(690, 25 600)), 70 Hz the nearest (the 37th harmonic) at 18 bins,
    // and the gear's ball-pass harmonics (24.2 Hz apart) miss 88.3 Hz by 8 Hz.
    let duration = 1.0;
    let lines = |m: &Lumped6| {
        let sim = simulate(m, &SimOptions::new(duration, FS)).unwrap();
        ["acc_x", "acc_y"].map(|c| common::hann_peak(sim.channel(c).unwrap(), FS, bpf - 3.0, bpf + 3.0, 0.05))
    };
    let (turning_lines, held_lines) = (lines(&turning), lines(&held));
    for (i, axis) in ["x", "y"].into_iter().enumerate() {
        let ((f_t, a_t), (_, a_h)) = (turning_lines[i], held_lines[i]);
        eprintln!(
            "ball pass {bpf:.3} Hz, acc_{axis}: quasi-static {:.4e} m/s² (U {:.4e} m); turning cage {a_t:.4e} m/s² \
             at {f_t:.2} Hz; held balls {a_h:.4e} m/s²",
            want[i], amplitude_m[i]
        );
        // Within the DFT resolution 1/T.
        assert!(
            (f_t - bpf).abs() < 1.0 / duration,
            "acc_{axis}: line at {f_t} Hz, ball pass {bpf} Hz"
        );
        // 2 %: the quasi-static estimate leaves out the dynamic amplification
        // 1/(1 − (f/f_n)²) (~0.1 %: the pinion's support modes lie at 2.4 kHz and above) and the mesh's
        // share of the motion; the peak search's grid (0.05 Hz) reads a Hann
        // line within 0.1 %.
        assert!(
            (a_t / want[i] - 1.0).abs() < 0.02,
            "acc_{axis}: line {a_t:e} vs quasi-static {:e} m/s²",
            want[i]
        );
        // Held balls: no line. Across the LOA nothing else moves (frictionless
        // rig A: 1e-17 m/s², round-off); along it the window's leakage of the
        // folded 70 Hz line (0.27 m/s², 18 bins away) reads ~1 % of the ball-pass
        // line there: below 3 %.
        let floor = if i == 0 { 1e-6 } else { 0.03 };
        assert!(
            a_h < floor * want[i],
            "held balls: acc_{axis} {a_h:e} m/s² at the ball pass frequency"
        );
    }
}

#[test]
fn an_unloaded_hertzian_bearing_is_refused_by_name() {
    // Without torque the mesh force is zero, and a zero-clearance ball set
    // has no tangent stiffness there (n k_c δ^{n−1} = 0 at δ = 0): the model
    // cannot be linearised, and says which bearings.
    let unloaded = [
        (r#"torque="40 N*m""#, r#"torque="0 N*m""#.to_string()),
        (r#"load_torque="146.09 N*m""#, r#"load_torque="0 N*m""#.to_string()),
    ];
    let rig = with_bearings("rig_a.urdf", "rig_a_hertz_unloaded", &|_| Law::Hertz(None), &unloaded);
    let err = Lumped6::from_rig(&rig, "main", &TvmsOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`pinion_bearing`") && err.contains("needs a load"),
        "{err}"
    );
}
