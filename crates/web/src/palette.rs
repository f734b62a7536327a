//! The app's one palette: every colour a plot draws in, by role.
//!
//! Chosen so that every pair stays apart for the colour-blind and every colour reads on both
//! themes: each has a contrast of at least 3:1 (WCAG's rule for graphics) against the light and
//! the dark theme's plot background, and every two colours of the palette differ by a CIE76
//! distance of at least 14 in normal vision and in simulated protanopia and deuteranopia (Viénot,
//! Brettel and Mollon 1999), which the tests check. The teaching colours (forces, the offset
//! `d_s`, the centres of rotation, the kinematic path) are never used for data: measured runs and
//! pins have their own, and pins are also dashed.

use egui::Color32;

/// The simulated run (the prediction).
pub const PREDICTION: Color32 = Color32::from_rgb(0, 114, 178);
/// Thrust arrows.
pub const THRUST: Color32 = Color32::from_rgb(0, 158, 115);
/// Motion-resistance arrows.
pub const RESISTANCE: Color32 = Color32::from_rgb(213, 94, 0);
/// Lateral-friction arrows.
pub const LATERAL: Color32 = Color32::from_rgb(75, 75, 255);
/// The turning-centre offset `d_s`.
pub const OFFSET: Color32 = Color32::from_rgb(60, 135, 255);
/// Centres of rotation (the body's and each track's) and their slip lines.
pub const ROTATION: Color32 = Color32::from_rgb(45, 150, 165);
/// The kinematic (no-slip) path.
pub const KINEMATIC: Color32 = Color32::from_rgb(195, 45, 60);
/// Pinned runs, in turn (drawn dashed).
pub const PINS: [Color32; 4] = [
    Color32::from_rgb(255, 0, 240),
    Color32::from_rgb(195, 135, 75),
    Color32::from_rgb(90, 105, 105),
    Color32::from_rgb(210, 60, 195),
];
/// Measured runs and tables, in turn (drawn solid).
pub const MEASURED: [Color32; 4] = [
    Color32::from_rgb(30, 165, 150),
    Color32::from_rgb(60, 135, 225),
    Color32::from_rgb(180, 75, 30),
    Color32::from_rgb(0, 120, 75),
];
/// A fitted run or prediction (after a fit): the first measured colour's partner, distinct from
/// the prediction.
pub const FITTED: Color32 = MEASURED[3];
/// The playback time's marker in the time series.
pub const NOW: Color32 = RESISTANCE;
/// Error text.
pub const ERROR: Color32 = Color32::from_rgb(215, 40, 40);
/// A warning or a reader's note.
pub const NOTE: Color32 = Color32::from_rgb(200, 110, 0);
/// The highlight around the control a lesson or the tour points at.
pub const HIGHLIGHT: Color32 = Color32::from_rgb(255, 170, 0);

/// The colour of the pin `k`.
pub fn pin(k: usize) -> Color32 {
    PINS[k % PINS.len()]
}

/// The colour of the measured run `k`.
pub fn measured(k: usize) -> Color32 {
    MEASURED[k % MEASURED.len()]
}

/// Every plotted colour by name, for the tests and the hook.
pub fn named() -> Vec<(&'static str, Color32)> {
    let mut v = vec![
        ("prediction", PREDICTION),
        ("thrust", THRUST),
        ("resistance", RESISTANCE),
        ("lateral friction", LATERAL),
        ("d_s", OFFSET),
        ("centre of rotation", ROTATION),
        ("kinematic path", KINEMATIC),
    ];
    for (k, c) in PINS.iter().enumerate() {
        v.push((["pin 1", "pin 2", "pin 3", "pin 4"][k], *c));
    }
    for (k, c) in MEASURED.iter().enumerate() {
        v.push((
            ["measured 1", "measured 2", "measured 3", "measured 4"][k],
            *c,
        ));
    }
    v
}

/// `[r, g, b]` of a colour.
pub fn rgb(c: Color32) -> [u8; 3] {
    [c.r(), c.g(), c.b()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lin(c: u8) -> f64 {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    }

    fn luminance(c: [f64; 3]) -> f64 {
        0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
    }

    fn contrast(a: Color32, bg: Color32) -> f64 {
        let l = |c: Color32| luminance([lin(c.r()), lin(c.g()), lin(c.b())]);
        let (x, y) = (l(a), l(bg));
        (x.max(y) + 0.05) / (x.min(y) + 0.05)
    }

    /// CIE L*a*b* of linear RGB.
    fn lab(l: [f64; 3]) -> [f64; 3] {
        let x = (0.4124 * l[0] + 0.3576 * l[1] + 0.1805 * l[2]) / 0.9505;
        let y = 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
        let z = (0.0193 * l[0] + 0.1192 * l[1] + 0.9505 * l[2]) / 1.089;
        let f = |t: f64| {
            if t > 0.008856 {
                t.cbrt()
            } else {
                7.787 * t + 16.0 / 116.0
            }
        };
        [
            116.0 * f(y) - 16.0,
            500.0 * (f(x) - f(y)),
            200.0 * (f(y) - f(z)),
        ]
    }

    /// The colour as a dichromat sees it (Viénot et al. 1999), in linear RGB.
    fn seen(c: Color32, m: &[[f64; 3]; 3]) -> [f64; 3] {
        let l = [lin(c.r()), lin(c.g()), lin(c.b())];
        let mut out = [0.0; 3];
        for (o, row) in out.iter_mut().zip(m) {
            *o = (row[0] * l[0] + row[1] * l[1] + row[2] * l[2]).clamp(0.0, 1.0);
        }
        out
    }

    const NORMAL: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    const PROTAN: [[f64; 3]; 3] = [
        [0.11238, 0.88762, 0.0],
        [0.11238, 0.88762, 0.0],
        [0.00401, -0.00401, 1.0],
    ];
    const DEUTAN: [[f64; 3]; 3] = [
        [0.29275, 0.70725, 0.0],
        [0.29275, 0.70725, 0.0],
        [-0.02234, 0.02234, 1.0],
    ];

    #[test]
    fn every_colour_reads_on_both_themes() {
        let light = egui::Visuals::light().extreme_bg_color;
        let dark = egui::Visuals::dark().extreme_bg_color;
        for (name, c) in named() {
            for bg in [light, dark, Color32::WHITE] {
                let k = contrast(c, bg);
                assert!(k >= 3.0, "{name} {c:?} on {bg:?}: contrast {k:.2}");
            }
        }
    }

    #[test]
    fn every_two_colours_stay_apart_for_the_colour_blind() {
        let all = named();
        for (i, (a, ca)) in all.iter().enumerate() {
            for (b, cb) in &all[i + 1..] {
                for (vision, m) in [("normal", NORMAL), ("protan", PROTAN), ("deutan", DEUTAN)] {
                    let (x, y) = (lab(seen(*ca, &m)), lab(seen(*cb, &m)));
                    let d = ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2))
                        .sqrt();
                    assert!(d >= 14.0, "{a} and {b} in {vision} vision: delta E {d:.1}");
                }
            }
        }
    }
}
