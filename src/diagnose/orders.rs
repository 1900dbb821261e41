//! The order-domain picture of a multi-shaft train's recording without a
//! tacho (issue 5 §3: the SpectraQuest recordings have no tacho, an estimated
//! sample rate and an unknown unit).
//!
//! 1. **Layout** ([`TrainLayout`]): every shaft's speed as an order of the
//!    input shaft, from the tooth numbers along the train; the train's period
//!    P, the fewest input revolutions after which every shaft is back at a
//!    whole turn (rig 32/80, 48/64: P = 10, every line a multiple of 0.1
//!    order).
//! 2. **Angle**: the input shaft's angle from the phase of the first stage's
//!    mesh line (`signal::order::speed_from_mesh_line`, Bonnardot et al.
//!    2005) in a band that no shaft's sideband enters, the line found first
//!    in the plain spectrum within ±5 % of the nominal, so
//!    that neither the nominal speed nor the estimated sample rate needs to be
//!    right; the rate check says what sample rate the nominal speed implies.
//! 3. **Blocks**: the channels resampled at a constant number of samples per
//!    input revolution and cut into blocks of P revolutions; each block's
//!    DFT bin k is order k/P (no window: every synchronous line is on a bin). The coherent mean over blocks is the spectrum of
//!    the train's synchronous average (McFadden 1987: averaging whole periods
//!    keeps the synchronous part); the spread of the blocks about it gives the
//!    noise of that mean, σ² = Σ|X_b − X̄|² / (B(B − 1)).
//! 4. **Lines** ([`LineKind`]): mesh harmonics of every stage (what a
//!    healthy model holds) and their combinations, and per shaft its harmonics
//!    and the sidebands it puts around every mesh harmonic (what a localised
//!    fault on that shaft adds: McFadden & Smith 1985). A bin that two shafts
//!    or a mesh share is nobody's evidence and counted in no shaft's family.

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use super::DiagnoseError;
use crate::scene::Rig;
use crate::signal::order::{angular_resample, speed_from_mesh_line, AngleInterpolation, MeshLine};

/// One shaft of the train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainShaft {
    /// Its link.
    pub link: String,
    /// Its speed in orders of the input shaft (positive).
    pub order: f64,
    /// The gears it carries (name, teeth).
    pub gears: Vec<(String, u32)>,
}

/// One mesh of the train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainMesh {
    /// Mesh name.
    pub name: String,
    /// Index of the pinion's and the gear's shafts in [`TrainLayout::shafts`].
    pub shafts: [usize; 2],
    /// The mesh frequency in orders of the input shaft.
    pub order: f64,
}

/// The shafts and meshes of a train and its period.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainLayout {
    /// Shafts, the input first.
    pub shafts: Vec<TrainShaft>,
    /// Meshes in scene order.
    pub meshes: Vec<TrainMesh>,
    /// Input revolutions after which every shaft is back at a whole turn.
    pub period_revs: usize,
    /// Teeth of the input shaft's gear in the first mesh that it drives.
    pub input_teeth: u32,
}

/// Largest train period searched (input revolutions).
const MAX_PERIOD_REVS: usize = 1000;

impl TrainLayout {
    /// The layout of `rig`'s gear train, its speeds propagated from the drive's
    /// input link through the meshes (ω_gear = ω_pinion z_p / z_g).
    pub fn from_rig(rig: &Rig) -> Result<Self, DiagnoseError> {
        let file = rig.source().display().to_string();
        let link_of = |gear: &str| {
            rig.gears()
                .iter()
                .find(|g| g.spec.name == gear)
                .map(|g| g.link.clone())
                .ok_or_else(|| DiagnoseError::Model(format!("{file}: gear `{gear}` is on no link")))
        };
        let input = rig.drive().input_link.clone();
        let mut shafts = vec![TrainShaft {
            link: input.clone(),
            order: 1.0,
            gears: Vec::new(),
        }];
        let mut meshes = Vec::new();
        let mut pending: Vec<&crate::scene::Mesh> = rig.meshes().iter().collect();
        while !pending.is_empty() {
            let before = pending.len();
            let mut rest = Vec::new();
            for m in pending {
                let (pl, gl) = (link_of(&m.spec.pinion.name)?, link_of(&m.spec.gear.name)?);
                let (zp, zg) = (m.spec.pinion.teeth, m.spec.gear.teeth);
                let known = |l: &str, s: &[TrainShaft]| s.iter().position(|x| x.link == l);
                let (ip, ig) = match (known(&pl, &shafts), known(&gl, &shafts)) {
                    (Some(i), Some(j)) => (i, j),
                    (Some(i), None) => {
                        let order = shafts[i].order * zp as f64 / zg as f64;
                        shafts.push(TrainShaft {
                            link: gl.clone(),
                            order,
                            gears: Vec::new(),
                        });
                        (i, shafts.len() - 1)
                    }
                    (None, Some(j)) => {
                        let order = shafts[j].order * zg as f64 / zp as f64;
                        shafts.push(TrainShaft {
                            link: pl.clone(),
                            order,
                            gears: Vec::new(),
                        });
                        (shafts.len() - 1, j)
                    }
                    (None, None) => {
                        rest.push(m);
                        continue;
                    }
                };
                for (i, name, z) in [(ip, &m.spec.pinion.name, zp), (ig, &m.spec.gear.name, zg)] {
                    if !shafts[i].gears.iter().any(|(n, _)| n == name) {
                        shafts[i].gears.push((name.clone(), z));
                    }
                }
                meshes.push(TrainMesh {
                    name: m.spec.name.clone(),
                    shafts: [ip, ig],
                    order: shafts[ip].order * zp as f64,
                });
            }
            if rest.len() == before {
                return Err(DiagnoseError::Model(format!(
                    "{file}: mesh `{}` is not connected to the drive's input link `{input}`",
                    rest[0].spec.name
                )));
            }
            pending = rest;
        }
        meshes.sort_by_key(|m| rig.meshes().iter().position(|x| x.spec.name == m.name));
        let first = meshes
            .iter()
            .find(|m| m.shafts.contains(&0))
            .ok_or_else(|| DiagnoseError::Model(format!("{file}: no mesh on the input link `{input}`")))?;
        let input_teeth = (first.order / shafts[0].order).round() as u32;
        let period_revs = (1..=MAX_PERIOD_REVS)
            .find(|p| shafts.iter().all(|s| is_whole(*p as f64 * s.order)))
            .ok_or_else(|| {
                DiagnoseError::Model(format!(
                    "{file}: the train's shafts come back to a whole turn only after more than \
                     {MAX_PERIOD_REVS} input revolutions"
                ))
            })?;
        Ok(TrainLayout {
            shafts,
            meshes,
            period_revs,
            input_teeth,
        })
    }

    /// The order of DFT bin `k` of a P-revolution block.
    pub fn order_of(&self, bin: usize) -> f64 {
        bin as f64 / self.period_revs as f64
    }

    /// The bin of `order` (None off the grid or below order 0).
    pub fn bin_of(&self, order: f64) -> Option<usize> {
        let b = order * self.period_revs as f64;
        (b >= 0.0 && is_whole(b)).then(|| b.round() as usize)
    }

    /// Index of the shaft on `link`.
    pub fn shaft_index(&self, link: &str) -> Option<usize> {
        self.shafts.iter().position(|s| s.link == link)
    }
}

fn is_whole(x: f64) -> bool {
    (x - x.round()).abs() < 1e-6
}

/// What a bin of the order grid is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    /// A mesh harmonic.
    Mesh,
    /// A sum or difference of two meshes' harmonics (weak in a healthy model;
    /// every one is also on a shaft's harmonic grid: the two-stage rig's are
    /// multiples of 6.4 = 16 × 0.4 orders).
    Combination,
    /// A harmonic of shaft i (up to [`SHAFT_HARMONICS_UP_TO_ORDER`]) and
    /// nothing else: unbalance, misalignment, run-out.
    Shaft(usize),
    /// A sideband of shaft i about a mesh harmonic of a mesh it takes part
    /// in, and nothing else (a harmonic of it at the same time allowed): the
    /// modulation a tooth of that shaft puts on the mesh once a turn.
    Sideband(usize),
    /// Claimed by two shafts, or by a shaft and a mesh.
    Shared,
    /// On no line of the train: noise and non-synchronous content only.
    Free,
}

/// Sidebands counted on each side of a mesh harmonic.
pub const SIDEBANDS: i64 = 3;
/// Shaft harmonics counted up to this order of the input shaft.
pub const SHAFT_HARMONICS_UP_TO_ORDER: f64 = 10.0;

/// The kind of every bin up to `max_order`.
pub fn line_kinds(layout: &TrainLayout, max_order: f64) -> Vec<LineKind> {
    let nbins = (max_order * layout.period_revs as f64).floor() as usize + 1;
    // 0: none, 1: combination, 2: harmonic (a harmonic wins).
    let mut mesh = vec![0u8; nbins];
    let mut shaft: Vec<Vec<usize>> = vec![Vec::new(); nbins];
    let mut sideband = vec![false; nbins];
    let mark_mesh = |o: f64, what: u8, mesh: &mut Vec<u8>| {
        if let Some(b) = layout.bin_of(o).filter(|b| *b < nbins && *b > 0) {
            mesh[b] = mesh[b].max(what);
        }
    };
    // Harmonics of each mesh and their sums and differences (two meshes at a time).
    let hmax: Vec<i64> = layout.meshes.iter().map(|m| (max_order / m.order) as i64).collect();
    for (i, m) in layout.meshes.iter().enumerate() {
        for h in 1..=hmax[i] {
            mark_mesh(h as f64 * m.order, 2, &mut mesh);
            for (j, n) in layout.meshes.iter().enumerate().skip(i + 1) {
                for g in 1..=hmax[j] {
                    mark_mesh(h as f64 * m.order + g as f64 * n.order, 1, &mut mesh);
                    mark_mesh((h as f64 * m.order - g as f64 * n.order).abs(), 1, &mut mesh);
                }
            }
        }
    }
    for (s, sh) in layout.shafts.iter().enumerate() {
        let mut claim = |o: f64, is_sideband: bool| {
            if let Some(b) = layout.bin_of(o).filter(|b| *b < nbins && *b > 0) {
                if !shaft[b].contains(&s) {
                    shaft[b].push(s);
                }
                sideband[b] |= is_sideband;
            }
        };
        let mut k = 1;
        while k as f64 * sh.order <= SHAFT_HARMONICS_UP_TO_ORDER + 1e-9 {
            claim(k as f64 * sh.order, false);
            k += 1;
        }
        for (i, m) in layout.meshes.iter().enumerate() {
            if !m.shafts.contains(&s) {
                continue;
            }
            for h in 1..=hmax[i] {
                for n in 1..=SIDEBANDS {
                    for sign in [-1.0, 1.0] {
                        claim(h as f64 * m.order + sign * n as f64 * sh.order, true);
                    }
                }
            }
        }
    }
    (0..nbins)
        .map(|b| match (mesh[b], shaft[b].as_slice()) {
            (_, _) if b == 0 => LineKind::Shared,
            (2, []) => LineKind::Mesh,
            (1, []) => LineKind::Combination,
            (0, [s]) if sideband[b] => LineKind::Sideband(*s),
            (0, [s]) => LineKind::Shaft(*s),
            (0, []) if is_on_any_shaft_grid(layout, b) => LineKind::Shared,
            (0, []) => LineKind::Free,
            _ => LineKind::Shared,
        })
        .collect()
}

/// Whether bin `b` is a harmonic of some shaft (beyond the counted ones):
/// such bins are not free of the train's synchronous content.
fn is_on_any_shaft_grid(layout: &TrainLayout, b: usize) -> bool {
    let o = layout.order_of(b);
    layout.shafts.iter().any(|s| is_whole(o / s.order)) || layout.meshes.iter().any(|m| is_whole(o / m.order))
}

/// The order-domain picture of some channels.
#[derive(Debug, Clone)]
pub struct OrderPicture {
    /// Mean input shaft speed, Hz.
    pub input_hz: f64,
    /// Channel names.
    pub channels: Vec<String>,
    /// Blocks per half (A: first, B: second).
    pub blocks: [usize; 2],
    /// Per half, channel and bin: power of the coherent mean |X̄|², and the noise
    /// power of that mean σ², in (channel unit)² (peak amplitude squared).
    pub power: [Vec<Vec<f64>>; 2],
    /// Same layout: σ².
    pub noise: [Vec<Vec<f64>>; 2],
    /// The same over all blocks: [power, noise] per channel and bin.
    pub whole: [Vec<Vec<f64>>; 2],
    /// What every bin is ([`line_kinds`] up to the picture's top).
    pub kinds: Vec<LineKind>,
}

/// Which blocks an evaluation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Blocks {
    /// The first half.
    A,
    /// The second half.
    B,
    /// All.
    Whole,
}

impl OrderPicture {
    /// (power, noise) of channel `c` in `blocks`.
    pub fn get(&self, blocks: Blocks, c: usize) -> (&[f64], &[f64]) {
        match blocks {
            Blocks::A => (&self.power[0][c], &self.noise[0][c]),
            Blocks::B => (&self.power[1][c], &self.noise[1][c]),
            Blocks::Whole => (&self.whole[0][c], &self.whole[1][c]),
        }
    }
}

/// The angle track and the rate check of a recording.
#[derive(Debug, Clone)]
pub struct InputTrack {
    /// Times at which the input shaft passes each tooth (`input_teeth` per turn), s.
    pub pulses_s: Vec<f64>,
    /// Pulses per input turn.
    pub pulses_per_rev: usize,
    /// Mean input speed, Hz (at the sidecar's sample rate).
    pub input_hz: f64,
    /// The sample rate that would put the mean speed at the nominal one, Hz.
    pub rate_if_nominal_hz: f64,
    /// The channel whose mesh line gave the angle.
    pub channel: String,
}

/// The input shaft's angle from the first stage's mesh line in the clearest channel.
pub fn track_input(
    layout: &TrainLayout,
    channels: &[(String, Vec<f64>)],
    sample_rate_hz: f64,
    nominal_input_hz: f64,
) -> Result<InputTrack, DiagnoseError> {
    let z = layout.input_teeth as f64;
    let nominal_mesh_hz = z * nominal_input_hz;
    if nominal_mesh_hz * 1.05 >= 0.5 * sample_rate_hz {
        return Err(DiagnoseError::Input(format!(
            "the first mesh line ({nominal_mesh_hz:.0} Hz at the nominal speed) lies above the Nyquist \
             frequency of {sample_rate_hz} Hz"
        )));
    }
    // The speed: of the spectrum's bins within ±5 % of the nominal first mesh
    // line, the one whose speed puts every mesh's harmonics 1–3 (below
    // 0.45 f_s) on the strongest lines, summed in log amplitude over the
    // channels (a fault's sideband comb can outgrow the mesh line itself, but
    // it does not carry the other stage's lines with it). Then the channel
    // whose first mesh line stands highest above its neighbourhood.
    let spectra = channels
        .iter()
        .map(|(_, x)| {
            crate::signal::spectrum::amplitude_spectrum(x, sample_rate_hz, crate::signal::spectrum::Window::Hann)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let Some(first) = spectra.first() else {
        return Err(DiagnoseError::Input("the recording has no channel to track".into()));
    };
    let df = first.axis.get(1).copied().unwrap_or(1.0);
    let amp_at = |sp: &crate::signal::spectrum::Spectrum, f: f64| {
        let k = (f / df).round() as usize;
        sp.amplitude.get(k).copied().unwrap_or(0.0)
    };
    let median_near = |sp: &crate::signal::spectrum::Spectrum, f: f64| {
        let (lo, hi) = (
            ((0.95 * f) / df) as usize,
            (((1.05 * f) / df) as usize).min(sp.amplitude.len()),
        );
        let mut v: Vec<f64> = sp.amplitude[lo.min(hi)..hi].to_vec();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0).max(1e-300)
    };
    let floors: Vec<Vec<f64>> = spectra
        .iter()
        .map(|sp| {
            layout
                .meshes
                .iter()
                .flat_map(|m| (1..=3).map(move |h| h as f64 * m.order * nominal_input_hz))
                .map(|f| median_near(sp, f))
                .collect()
        })
        .collect();
    let score = |f_in: f64| -> f64 {
        let mut total = 0.0;
        for (sp, floor) in spectra.iter().zip(&floors) {
            let lines = layout
                .meshes
                .iter()
                .flat_map(|m| (1..=3).map(move |h| h as f64 * m.order));
            for (o, fl) in lines.zip(floor) {
                if o * f_in < 0.45 * sample_rate_hz {
                    total += (amp_at(sp, o * f_in).max(1e-300) / fl).ln();
                }
            }
        }
        total
    };
    let (lo, hi) = (
        (0.95 * nominal_mesh_hz / df) as usize,
        (1.05 * nominal_mesh_hz / df).ceil() as usize,
    );
    let f_mesh = (lo..=hi)
        .map(|k| k as f64 * df)
        .max_by(|a, b| score(a / z).total_cmp(&score(b / z)))
        .unwrap_or(nominal_mesh_hz);
    let c = (0..spectra.len())
        .max_by(|a, b| {
            let r = |i: usize| amp_at(&spectra[i], f_mesh) / median_near(&spectra[i], f_mesh);
            r(*a).total_cmp(&r(*b))
        })
        .unwrap_or(0);
    let f_peak = f_mesh;
    // The band keeps out every shaft's first sideband: half the lowest shaft
    // order either side (0.15 order on the two-stage rig). A fault's
    // sidebands inside the band would modulate the tracked phase.
    let lowest = layout.shafts.iter().map(|s| s.order).fold(f64::INFINITY, f64::min);
    let line = MeshLine {
        teeth: layout.input_teeth as usize,
        harmonic: 1,
        nominal_shaft_hz: f_peak / z,
        half_band_hz: 0.5 * lowest.min(1.0) * f_peak / z,
    };
    let profile = speed_from_mesh_line(&channels[c].1, sample_rate_hz, &line)?;
    let ppr = layout.input_teeth as usize;
    let pulses_s = profile.pulse_times_s(ppr);
    let revs = pulses_s.len().saturating_sub(1) / ppr;
    if revs < 4 * layout.period_revs {
        return Err(DiagnoseError::Input(format!(
            "the recording holds {revs} input revolutions; the order picture needs at least {} (four \
             blocks of the train's period of {} revolutions)",
            4 * layout.period_revs,
            layout.period_revs
        )));
    }
    let input_hz = (pulses_s.len() - 1) as f64 / ppr as f64 / (pulses_s[pulses_s.len() - 1] - pulses_s[0]);
    Ok(InputTrack {
        input_hz,
        rate_if_nominal_hz: sample_rate_hz * nominal_input_hz / input_hz,
        pulses_s,
        pulses_per_rev: ppr,
        channel: channels[c].0.clone(),
    })
}

/// The picture of `channels` on the input track, orders up to `max_order`.
pub fn picture(
    layout: &TrainLayout,
    track: &InputTrack,
    channels: &[(String, Vec<f64>)],
    sample_rate_hz: f64,
    max_order: f64,
) -> Result<OrderPicture, DiagnoseError> {
    // Samples per revolution: the even number at or below the time samples per
    // revolution, so the resampling does not interpolate into aliasing.
    let spr = (((sample_rate_hz / track.input_hz) as usize) / 2 * 2).max(8);
    let p = layout.period_revs;
    let len = spr * p;
    let nbins = (max_order * p as f64).floor() as usize + 1;
    if 2 * nbins >= len {
        return Err(DiagnoseError::Input(format!(
            "orders up to {max_order} need more than {spr} samples per revolution"
        )));
    }
    // No window: a block is a whole number of the train's periods on the
    // angle grid, so every synchronous line sits on its bin and leaks into
    // none (a Hann window would put half its amplitude into the bins ±1/P
    // order away, which are other shafts' harmonics: 32.1 = 107 × 0.3).
    let fft = FftPlanner::new().plan_fft_forward(len);
    let mut out = Vec::with_capacity(channels.len());
    let mut nblocks = 0;
    for (_, x) in channels {
        let ang = angular_resample(
            x,
            sample_rate_hz,
            &track.pulses_s,
            track.pulses_per_rev,
            spr,
            AngleInterpolation::MonotoneCubic,
        )?;
        let blocks = ang.samples.len() / len;
        nblocks = blocks;
        let mut spectra: Vec<Vec<Complex<f64>>> = Vec::with_capacity(blocks);
        for b in 0..blocks {
            let seg = &ang.samples[b * len..(b + 1) * len];
            let mean = seg.iter().sum::<f64>() / len as f64;
            let mut buf: Vec<Complex<f64>> = seg.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
            fft.process(&mut buf);
            spectra.push(buf[..nbins].iter().map(|v| v * (2.0 / len as f64)).collect());
        }
        out.push(spectra);
    }
    if nblocks < 4 {
        return Err(DiagnoseError::Input(format!(
            "the recording holds {nblocks} blocks of the train's period ({p} input revolutions); at least 4 \
             are needed (two per half)"
        )));
    }
    let half = nblocks / 2;
    let stats = |range: std::ops::Range<usize>| -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let n = range.len() as f64;
        let mut pw = Vec::new();
        let mut nz = Vec::new();
        for spectra in &out {
            let mut p_c = vec![0.0; nbins];
            let mut n_c = vec![0.0; nbins];
            for k in 0..nbins {
                let mean: Complex<f64> = range.clone().map(|b| spectra[b][k]).sum::<Complex<f64>>() / n;
                let var: f64 = range.clone().map(|b| (spectra[b][k] - mean).norm_sqr()).sum::<f64>() / (n - 1.0);
                p_c[k] = mean.norm_sqr();
                n_c[k] = var / n;
            }
            pw.push(p_c);
            nz.push(n_c);
        }
        (pw, nz)
    };
    let (pa, na) = stats(0..half);
    let (pb, nb) = stats(half..2 * half);
    let (pw, nw) = stats(0..nblocks);
    Ok(OrderPicture {
        input_hz: track.input_hz,
        channels: channels.iter().map(|(n, _)| n.clone()).collect(),
        blocks: [half, half],
        power: [pa, pb],
        noise: [na, nb],
        whole: [pw, nw],
        kinds: line_kinds(layout, max_order),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_stage() -> Rig {
        crate::scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenes/spectraquest_gfd.urdf"
        )))
        .unwrap()
    }

    #[test]
    fn layout_of_the_two_stage_train() {
        // 32 → 80 then 48 → 64: shaft orders 1, 0.4, 0.3; mesh orders 32 and
        // 32·48/80 = 19.2; every shaft back at a whole turn after 10 input
        // revolutions (0.4·10 = 4, 0.3·10 = 3), not fewer.
        let l = TrainLayout::from_rig(&two_stage()).unwrap();
        let orders: Vec<f64> = l.shafts.iter().map(|s| s.order).collect();
        assert_eq!(orders.len(), 3);
        assert!((orders[1] - 0.4).abs() < 1e-12 && (orders[2] - 0.3).abs() < 1e-12);
        assert!((l.meshes[0].order - 32.0).abs() < 1e-12 && (l.meshes[1].order - 19.2).abs() < 1e-12);
        assert_eq!(l.period_revs, 10);
        assert_eq!(l.input_teeth, 32);
    }

    #[test]
    fn line_kinds_keep_shared_bins_out_of_every_family() {
        let l = TrainLayout::from_rig(&two_stage()).unwrap();
        let k = line_kinds(&l, 40.0);
        // 32 is the first mesh; 12.8 = 32 − 19.2 a combination; 31 = 32 − 1
        // is the input's sideband alone; 31.6 = 32 − 0.4 the intermediate
        // shaft's; 32.3 the output's... which does not mesh at stage 1, so it
        // is nobody's family there, but 19.2 + 0.3 is the output's.
        assert_eq!(k[320], LineKind::Mesh);
        assert_eq!(k[128], LineKind::Combination);
        assert_eq!(k[192], LineKind::Mesh);
        assert_eq!(k[310], LineKind::Sideband(0));
        assert_eq!(k[316], LineKind::Sideband(1));
        assert_eq!(k[195], LineKind::Sideband(2));
        // 0.3 is the output shaft's first harmonic.
        assert_eq!(k[3], LineKind::Shaft(2));
        // 1.2 is a harmonic of both the intermediate (3·0.4) and the output (4·0.3).
        assert_eq!(k[12], LineKind::Shared);
        // 0.1 is on no shaft's or mesh's grid.
        assert_eq!(k[1], LineKind::Free);
    }
}
