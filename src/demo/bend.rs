//! The reference bend of one joint, in the joint's bending plane: a mitre with a rounded
//! outside and a clean crease inside, with the sleeve's material slid along it.
//!
//! Coordinates are those of the joint's proximal frame: `x` along the bone (the joint at 0,
//! the distal bone at `x > 0`) and `h` the offset in the bending direction (the side the distal
//! bone swings towards, the *inner* side). The distal bone is turned by `phi`.
//!
//! Every line of the sleeve parallel to the bone (a *generator*, fixed `h`) follows the
//! offset, at distance `h`, of a centre line that turns through a fillet of radius `R`: the
//! proximal line up to the mitre, an arc of radius `M(h) − h` centred on the mitre line, the
//! distal line. `M(h)` is a smooth maximum of `h` and `R`, so outer generators get round arcs
//! (the stretched skin over the elbow) and inner ones a near-sharp corner on the mitre plane
//! (the crease where forearm meets upper arm). Inner generators get much shorter than at
//! rest, outer ones longer (or, for a round fillet at a sharp angle, a little shorter); the
//! material of each generator is slid along it by a smooth monotone remap over a window that
//! grows with the mitre depth, so material keeps its order along the bone (no folds) and the
//! proximal limb stays on its side of the mitre plane, the distal limb on the other: the
//! limbs meet in a crease instead of passing through each other. [`spread`] gives the
//! sideways widening that pays back the squeezed volume.
//!
//! At `phi = 0` the bend is the identity; it is smooth (C¹) in `x`, `h` and `phi`, and the
//! first-order term in `phi` is linear in the rotation vector, so a ball joint built from it
//! is differentiable at rest too.

/// Shape parameters of one joint's bend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BendShape {
    /// Radius `R` of the centre line's fillet (metres): the outside's roundness.
    pub fillet: f64,
    /// Half-width of the remap window at zero mitre depth (metres).
    pub window: f64,
    /// How fast the window grows with the mitre depth (dimensionless, > 1.5 for a monotone
    /// remap with a cubic smoothstep).
    pub window_growth: f64,
    /// Softness of the smooth maximum `M(h)` (metres): how rounded the crease is.
    pub crease_softness: f64,
    /// Generators further inside than this size the window as if they were here; keeps
    /// far-away fat parts (a torso) out of a small joint's window.
    pub window_h_cap: f64,
}

/// Where a rest point of the bending plane goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BendPoint {
    /// Posed coordinate along the proximal bone.
    pub x: f64,
    /// Posed coordinate in the bending direction.
    pub h: f64,
    /// Angle of the generator's tangent, from 0 (proximal) to `phi` (distal): the local
    /// rotation of the material, for composing with other deformations.
    pub angle: f64,
    /// How much the generator is stretched here (`dσ/dx`, 1 at rest, < 1 when compressed).
    pub stretch: f64,
}

/// How much the section widens along the hinge axis at `x` (1 at rest): the flesh that the
/// bend squeezes out of the sleeve's neutral line (`h = 0`) pushed sideways, as
/// `compression^-gamma`. The compression profile is a quintic smoothstep's slope (C¹ in `x`
/// and in `phi`), and the neutral line's length change is `R·(phi − 2·tan(phi/2))`, which has
/// no first-order term, so the widening is smooth in a ball joint's rotation vector too.
pub(crate) fn spread(shape: &BendShape, phi: f64, x: f64, gamma: f64) -> f64 {
    if phi <= 0.0 {
        return 1.0;
    }
    let t = (0.5 * phi).tan();
    let eps = shape.crease_softness;
    let m = smooth_max(0.0, shape.fillet, eps);
    let excess = phi * m - 2.0 * m * t;
    let half = shape.window + shape.window_growth * m * t;
    let u = ((x + half) / (2.0 * half)).clamp(0.0, 1.0);
    let slope = 30.0 * u * u * (1.0 - u) * (1.0 - u) / (2.0 * half);
    (1.0 + excess * slope).max(0.1).powf(-gamma)
}

/// `(a + b + sqrt((a − b)² + eps²)) / 2`: a smooth maximum, within `eps / 2` of `max(a, b)`.
pub(crate) fn smooth_max(a: f64, b: f64, eps: f64) -> f64 {
    0.5 * (a + b + ((a - b) * (a - b) + eps * eps).sqrt())
}

/// The smooth minimum matching [`smooth_max`].
pub(crate) fn smooth_min(a: f64, b: f64, eps: f64) -> f64 {
    -smooth_max(-a, -b, eps)
}

/// Bends the rest point `(x, h)` by `phi` radians (`phi >= 0`).
pub(crate) fn bend(shape: &BendShape, phi: f64, x: f64, h: f64) -> BendPoint {
    if phi <= 0.0 {
        return BendPoint {
            x,
            h,
            angle: 0.0,
            stretch: 1.0,
        };
    }
    let t = (0.5 * phi).tan();
    let eps = shape.crease_softness;
    // The generator's geometry: proximal line to `corner`, arc of radius `rho`, distal line.
    let m = smooth_max(h, shape.fillet, eps);
    let rho = m - h;
    let corner = -m * t;
    let turn = phi * rho;
    // Posed length minus rest length of the generator (negative inside: compression).
    let excess = turn - 2.0 * m * t;
    // The window covers the mitre depth with room for a monotone remap.
    let h_window = smooth_min(h, shape.window_h_cap, eps);
    let depth = smooth_max(h_window, shape.fillet, eps) * t;
    let half = shape.window + shape.window_growth * depth;
    let u = ((x + half) / (2.0 * half)).clamp(0.0, 1.0);
    let step = u * u * (3.0 - 2.0 * u);
    let slope = 6.0 * u * (1.0 - u) / (2.0 * half);
    let sigma = x + excess * step;
    let stretch = 1.0 + excess * slope;
    if sigma <= corner {
        BendPoint {
            x: sigma,
            h,
            angle: 0.0,
            stretch,
        }
    } else if sigma <= corner + turn {
        let angle = (sigma - corner) / rho;
        BendPoint {
            x: corner + rho * angle.sin(),
            h: m - rho * angle.cos(),
            angle,
            stretch,
        }
    } else {
        let distal = sigma - excess;
        let (sin, cos) = phi.sin_cos();
        BendPoint {
            x: distal * cos - h * sin,
            h: distal * sin + h * cos,
            angle: phi,
            stretch,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    const SHAPE: BendShape = BendShape {
        fillet: 0.015,
        window: 0.03,
        window_growth: 1.7,
        crease_softness: 0.006,
        window_h_cap: 0.06,
    };

    fn rotated(phi: f64, x: f64, h: f64) -> (f64, f64) {
        let (s, c) = phi.sin_cos();
        (x * c - h * s, x * s + h * c)
    }

    #[test]
    fn identity_at_rest_and_rigid_outside_the_window() {
        for &(x, h) in &[(-0.2, 0.03), (0.0, -0.04), (0.1, 0.0)] {
            let p = bend(&SHAPE, 0.0, x, h);
            assert_eq!((p.x, p.h), (x, h));
        }
        let phi = 100f64.to_radians();
        for &h in &[-0.04, -0.01, 0.0, 0.02, 0.04] {
            let p = bend(&SHAPE, phi, -0.5, h);
            assert!((p.x + 0.5).abs() < 1e-12 && (p.h - h).abs() < 1e-12);
            let q = bend(&SHAPE, phi, 0.5, h);
            let (rx, rh) = rotated(phi, 0.5, h);
            assert!((q.x - rx).abs() < 1e-12 && (q.h - rh).abs() < 1e-12);
            assert!((q.angle - phi).abs() < 1e-12);
        }
    }

    #[test]
    fn generators_are_monotone_and_continuous() {
        for &deg in &[5.0f64, 45.0, 90.0, 145.0] {
            let phi = deg.to_radians();
            for k in 0..=16 {
                let h = -0.045 + 0.09 * f64::from(k) / 16.0;
                let mut last = bend(&SHAPE, phi, -0.6, h);
                for i in 1..=2400 {
                    let x = -0.6 + 1.2 * f64::from(i) / 2400.0;
                    let p = bend(&SHAPE, phi, x, h);
                    let step = ((p.x - last.x).powi(2) + (p.h - last.h).powi(2)).sqrt();
                    assert!(p.stretch > 0.05, "{deg}° h={h} x={x}: {}", p.stretch);
                    assert!(step < 1.6 * 0.0005 * 1.5, "{deg}° h={h} x={x}: jump {step}");
                    assert!(p.angle >= last.angle - 1e-12, "{deg}° h={h} x={x}");
                    last = p;
                }
            }
        }
    }

    #[test]
    fn limbs_stay_on_their_side_of_the_mitre() {
        // The mitre line is perpendicular to the mean bone direction (cos φ/2, sin φ/2).
        for &deg in &[30.0f64, 90.0, 145.0] {
            let phi = deg.to_radians();
            let (s, c) = (0.5 * phi).sin_cos();
            for k in 0..=8 {
                let h = -0.04 + 0.08 * f64::from(k) / 8.0;
                for i in 1..200 {
                    let x = 0.3 * f64::from(i) / 200.0;
                    let proximal = bend(&SHAPE, phi, -x, h);
                    let distal = bend(&SHAPE, phi, x, h);
                    assert!(proximal.x * c + proximal.h * s <= 1e-12, "{deg} {h} {x}");
                    assert!(distal.x * c + distal.h * s >= -1e-12, "{deg} {h} {x}");
                }
            }
        }
    }

    #[test]
    fn inner_side_compresses_and_outer_side_stretches() {
        let phi = 90f64.to_radians();
        assert!(bend(&SHAPE, phi, 0.0, 0.04).stretch < 0.7);
        assert!(bend(&SHAPE, phi, 0.0, -0.04).stretch > 1.2);
    }
}
